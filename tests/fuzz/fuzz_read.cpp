// libFuzzer target for one reader family, chosen at build time (TPDM_FUZZ_FORMAT:
// off, obj, ply or stl): every input is a mesh or a tpdm::Error, never a
// crash, a hang, a leak or another exception; a mesh read goes through the
// metric (the geometry code too, not only the parsing).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/io.hpp"
#include "tpdm/parallel.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tpdm::set_thread_count(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tpdm::Mesh m = tpdm::parse_mesh(bytes, tpdm::MeshFormat::TPDM_FUZZ_FORMAT, "fuzz");
    for (const tpdm::Triangle& t : m.triangles)
      for (tpdm::Index v : t)
        if (v >= m.points.size()) std::abort();
    if (m.points.size() <= 2000) tpdm::compare(m, m);
  } catch (const tpdm::Error& e) {
    if (e.code() == tpdm::ErrorCode::internal) std::abort();
  }
  return 0;
}
