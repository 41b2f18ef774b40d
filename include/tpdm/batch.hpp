// Many pairs at once: tpdm batch, tpdm eval, tpdm compare REF DIST1 DIST2 ...
// and the Python module's batch. One row per (reference, distorted); each
// reference is read and prepared once (PreparedReference), and a row that
// fails (a missing file, a mesh that cannot be compared) is reported with its
// error while the others go on.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tpdm/compare.hpp"
#include "tpdm/error.hpp"
#include "tpdm/fmpd.hpp"
#include "tpdm/io.hpp"
#include "tpdm/metrics.hpp"
#include "tpdm/msdm2.hpp"
#include "tpdm/statistics.hpp"
#include "tpdm/surface_distance.hpp"

namespace tpdm {

struct MeshInfo {
  std::string file;
  std::size_t vertices = 0, faces = 0;  // faces after triangulation
};

// One row of a table of pairs. Other columns are carried through to the output.
struct PairRow {
  std::string reference, distorted;  // paths (resolved against the table's folder)
  std::vector<std::string> extra;    // the values of the table's other columns, in its order
  std::size_t line = 0;              // line in the table's file (0: made in memory)
};

struct PairTable {
  std::vector<std::string> extra_columns;  // names of the other columns, in the file's order
  std::vector<PairRow> rows;
};

// A CSV file (RFC 4180 quotes, a BOM, LF, CRLF or CR line ends, '#' comment
// lines) whose header names the columns `reference` and `distorted`, and
// every one of `required`; relative paths are taken from the file's folder.
// Throws tpdm::Error (bad_input) with the file and line.
PairTable read_pair_table(const std::string& path, const std::vector<std::string>& required = {});
// The same from text already in memory; `name` is used in messages, relative
// paths are taken from `folder`.
PairTable parse_pair_table(std::string_view text, const std::string& name, const std::string& folder,
                           const std::vector<std::string>& required = {});

struct PairOptions {
  std::vector<MetricKind> metrics{MetricKind::tpdm};
  CompareOptions compare;    // TPDM's options
  SamplingOptions sampling;  // Hausdorff and RMS
  Msdm2Options msdm2;
  FmpdOptions fmpd;
  ReadOptions read;
};

// What one pair gave, or why it failed.
struct PairResult {
  MeshInfo reference, distorted;
  std::optional<CompareResult> tpdm;         // with MetricKind::tpdm
  std::optional<SurfaceDistance> distances;  // with MetricKind::hausdorff or rms
  std::optional<Msdm2Result> msdm2;          // with MetricKind::msdm2
  std::optional<FmpdResult> fmpd;            // with MetricKind::fmpd
  std::optional<Summary> ltpdm_summary;      // the spread of LTPDM over the reference's vertices
  std::optional<Summary> distance_summary;   // of the matched distances (with CompareOptions::details)
  std::vector<std::string> warnings;         // of reading and comparing, each once
  std::string error;                         // non-empty: this pair failed (the message); others went on
  ErrorCode error_code = ErrorCode::internal;
  double seconds = 0;                        // of this pair, reading included
};

// One pair of meshes in memory; `prepared` (may be null) must be of `reference`
// with options.compare. Without it, a reference whose vertices lie in no
// local order is renumbered for the pair's metrics, the per-vertex values
// given back in the files' orders (docs/choices.md, "Vertex order"). Errors
// are thrown, not caught.
PairResult compare_pair(const Mesh& reference, const Mesh& distorted, const PairOptions& options,
                        const PreparedReference* prepared = nullptr);

// compare_pair's result (the same bits) without a copy of the meshes: a pair
// that compare_pair would renumber is renumbered in place while it runs
// (1M vertices: about 100 MB less at the peak), and the meshes are as given
// again, bit for bit, when it returns (and when it throws, unless putting
// them back runs out of memory too).
PairResult compare_pair_in_place(Mesh& reference, Mesh& distorted, const PairOptions& options);

// A reference held for many pairs (run_pairs' each reference, the Python
// module's PreparedReference and file references): TPDM's side prepared once
// (PreparedReference, with MetricKind::tpdm), on a renumbered copy when the
// mesh's vertices lie in no local order (docs/choices.md, "Vertex order").
// compare(d) gives compare_pair(mesh, d, options)'s numbers (the same bits
// where the mesh is in a local order, else to rounding). It refers to `mesh`,
// which must outlive it. Errors (an empty mesh) are thrown.
class PairReference {
 public:
  PairReference(const Mesh& mesh, const PairOptions& options);
  ~PairReference();
  PairReference(const PairReference&) = delete;
  PairReference& operator=(const PairReference&) = delete;
  const Mesh& mesh() const;
  // One pair, against `distorted`; errors are thrown, not caught.
  PairResult compare(const Mesh& distorted) const;
  // The same bits, with a distorted mesh that the pair renumbers renumbered
  // in place while it runs instead of copied (compare_pair_in_place), and
  // put back, bit for bit, when it returns (run_pairs).
  PairResult compare_in_place(Mesh& distorted) const;
  // One row of run_pairs: the file `distorted` read (options.read) and
  // compared in place, with the reference's reading warnings and then its
  // own after the comparison's, each once; a file that cannot be read, a pair
  // that cannot be compared or memory that runs out is the result's error,
  // not thrown. Sets `distorted` and `seconds` (reading included), not
  // `reference`; `read`, where given, receives the mesh (null if unread).
  PairResult compare_file(const std::string& distorted, const std::vector<std::string>& reference_warnings,
                          std::unique_ptr<Mesh>* read = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct PairRun {
  // Rows to leave out (an earlier run did them); may be empty.
  std::function<bool(std::size_t row)> skip;
  // Called as each row ends (in the order rows run), with its meshes as read
  // (null when reading failed) and its result, per-vertex arrays included.
  std::function<void(std::size_t row, const PairResult& result, const Mesh* reference, const Mesh* distorted)> done;
  // Called as each row starts: rows started so far, the rows to run, the row.
  std::function<void(std::size_t started, std::size_t total, const PairRow& row)> progress;
  bool keep_per_vertex = false;  // keep CompareResult's per-vertex arrays in the returned results
};

// Every row, grouped by reference in the order of each reference's first row
// (a reference is read, prepared and held once, then dropped); results in
// the rows' order. Each comparison uses all threads.
std::vector<PairResult> run_pairs(const std::vector<PairRow>& rows, const PairOptions& options, const PairRun& run = {});

}  // namespace tpdm
