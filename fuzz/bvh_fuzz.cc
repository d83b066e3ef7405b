// The BVH reader (mocap::ReadBvh) on arbitrary bytes, with its default options.
#include "fuzz_target.h"
#include "wbmo/mocap/bvh.h"

WBMO_FUZZ_TARGET(bvh) {
  const auto file = wbmo::fuzz::WriteInput(data, size, "input.bvh");
  return wbmo::fuzz::AcceptOrReject([&] { (void)wbmo::mocap::ReadBvh(file); });
}
