// libFuzzer target for the CSV tables of tpdm batch and tpdm eval (RFC 4180
// quotes, BOM, line ends, the header's columns, MOS values).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "tpdm/batch.hpp"
#include "tpdm/error.hpp"
#include "tpdm/evaluation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tpdm::PairTable t = tpdm::parse_pair_table(text, "fuzz.csv", "folder");
    for (const tpdm::PairRow& r : t.rows)
      if (r.extra.size() != t.extra_columns.size() || r.reference.empty() || r.distorted.empty()) std::abort();
  } catch (const tpdm::Error& e) {
    if (e.code() != tpdm::ErrorCode::bad_input) std::abort();
  }
  try {
    tpdm::manifest_from(tpdm::parse_pair_table(text, "fuzz.csv", "", {"model", "mos"}), "fuzz.csv");
  } catch (const tpdm::Error& e) {
    if (e.code() != tpdm::ErrorCode::bad_input) std::abort();
  }
  return 0;
}
