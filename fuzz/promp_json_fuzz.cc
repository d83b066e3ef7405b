// The ProMP file reader (promp::LoadProMP: JSON text -> validated ProMP) on arbitrary bytes.
#include "fuzz_target.h"
#include "wbmo/promp/promp_io.h"

WBMO_FUZZ_TARGET(promp_json) {
  const auto file = wbmo::fuzz::WriteInput(data, size, "promp.json");
  return wbmo::fuzz::AcceptOrReject([&] { (void)wbmo::promp::LoadProMP(file); });
}
