// The Xsens MVNX reader (mocap::ReadMvnx) on arbitrary bytes.
#include "fuzz_target.h"
#include "wbmo/mocap/mvnx.h"

WBMO_FUZZ_TARGET(mvnx) {
  const auto file = wbmo::fuzz::WriteInput(data, size, "input.mvnx");
  return wbmo::fuzz::AcceptOrReject([&] { (void)wbmo::mocap::ReadMvnx(file); });
}
