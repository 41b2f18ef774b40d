// Results as JSON and CSV text (records.hpp).
#include "tpdm/records.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "csv.hpp"

#ifndef TPDM_VERSION
#define TPDM_VERSION "0.0.0"
#endif

namespace tpdm {

namespace {

using json = nlohmann::ordered_json;

std::string dump(const json& j, int indent) {
  // Invalid UTF-8 (a file name in another encoding) becomes U+FFFD.
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

json mesh_json(const MeshInfo& m) { return {{"file", m.file}, {"vertices", m.vertices}, {"faces", m.faces}}; }

json options_json(const PairOptions& p) {
  const CompareOptions& o = p.compare;
  json metrics = json::array();
  for (MetricKind m : p.metrics) metrics.push_back(metric_name(m));
  return {{"metrics", metrics},
          {"radius_ratio", o.radius_ratio},
          {"box", o.box == BoxKind::principal ? "principal" : "axis_aligned"},
          {"compensate_borders", o.compensate_borders},
          {"epsilon_ratio", o.epsilon_ratio},
          {"anisotropy_threshold", o.anisotropy_threshold},
          {"weight_min", o.weight_min},
          {"weight_max", o.weight_max},
          {"roughness_percentiles", {o.low_percentile, o.high_percentile}},
          {"minkowski_p", o.minkowski_p},
          {"score_a", o.score_a},
          {"score_b", o.score_b},
          {"fix_components", o.fix_components},
          {"local_percentile", o.local_percentile},
          {"weld", o.weld},
          {"samples_per_face", p.sampling.samples_per_face},
          {"seed", p.sampling.seed},
          {"msdm2", {{"scales", p.msdm2.scales}, {"radius_first", p.msdm2.radius_first},
                     {"radius_step", p.msdm2.radius_step}, {"neighbourhood_factor", p.msdm2.neighbourhood_factor},
                     {"structure_weight", p.msdm2.structure_weight}, {"pooling_exponent", p.msdm2.pooling_exponent},
                     {"barycentric", p.msdm2.barycentric},
                     {"both_directions", p.msdm2.both_directions}}},
          {"fmpd", {{"cot_min", p.fmpd.cot_min}, {"cot_max", p.fmpd.cot_max}, {"exponent", p.fmpd.exponent},
                    {"slope", p.fmpd.slope}, {"floor", p.fmpd.floor}, {"ceiling", p.fmpd.ceiling},
                    {"ceiling_factor", p.fmpd.ceiling_factor}, {"scale", p.fmpd.scale}}}};
}

json stages_json(const StageSeconds& s) {
  return {{"adjacency", s.adjacency},     {"curvature_reference", s.curvature_reference},
          {"curvature_distorted", s.curvature_distorted}, {"roughness", s.roughness},
          {"matching", s.matching},       {"distance", s.distance},
          {"components", s.components},   {"pooling", s.pooling}};
}

json summary_json(const Summary& s) {
  json percentiles = json::object();
  for (int k = 0; k < 6; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%g", Summary::kPercentiles[k]);
    percentiles[name] = s.percentiles[k];
  }
  return {{"count", s.count}, {"mean", s.mean},   {"std", s.std},
          {"min", s.min},     {"max", s.max},     {"percentiles", percentiles},
          {"histogram", {{"edges", s.edges}, {"counts", s.counts}}}};
}

json distance_json(const SurfaceDistance& d) {
  auto one = [&](const OneSidedDistance& o) {
    return json{{"hausdorff", o.hausdorff}, {"rms", o.rms}, {"mean", o.mean}, {"samples", o.samples}};
  };
  return {{"reference_to_distorted", one(d.ab)},
          {"distorted_to_reference", one(d.ba)},
          {"hausdorff", d.hausdorff},
          {"hausdorff_relative", d.hausdorff / d.diagonal},
          {"rms", d.rms},
          {"rms_relative", d.rms / d.diagonal},
          {"mrms", d.mrms},
          {"mrms_relative", d.mrms / d.diagonal},
          {"diagonal", d.diagonal}};
}

// The values of a batch row, by column (null where not computed).
json row_values(const PairResult& r, const std::vector<MetricKind>& metrics) {
  json v = json::object();
  const bool ok = r.error.empty();
  if (wants(metrics, MetricKind::tpdm)) {
    const bool have = ok && r.tpdm;
    v["tpdm"] = have ? json(r.tpdm->tpdm) : json(nullptr);
    v["score"] = have ? json(r.tpdm->score) : json(nullptr);
    v["ltpdm_p95"] = have ? json(r.tpdm->ltpdm_p95) : json(nullptr);
    v["ltpdm_max"] = have ? json(r.tpdm->ltpdm_max) : json(nullptr);
  }
  if (wants(metrics, MetricKind::msdm2)) {
    const bool have = ok && r.msdm2;
    v["msdm2"] = have ? json(r.msdm2->msdm2) : json(nullptr);
    // Null also when only MEPP2's direction was computed (NaN).
    v["msdm2_reverse"] = have && !std::isnan(r.msdm2->reverse) ? json(r.msdm2->reverse) : json(nullptr);
    v["msdm2_symmetric"] = have && !std::isnan(r.msdm2->symmetric) ? json(r.msdm2->symmetric) : json(nullptr);
  }
  if (wants(metrics, MetricKind::fmpd)) {
    const bool have = ok && r.fmpd;
    v["fmpd"] = have ? json(r.fmpd->fmpd) : json(nullptr);
    v["fmpd_unclamped"] = have ? json(r.fmpd->unclamped) : json(nullptr);
  }
  const bool have = ok && r.distances;
  if (wants(metrics, MetricKind::hausdorff)) {
    v["hausdorff"] = have ? json(r.distances->hausdorff) : json(nullptr);
    v["hausdorff_relative"] = have ? json(r.distances->hausdorff / r.distances->diagonal) : json(nullptr);
  }
  if (wants(metrics, MetricKind::rms)) {
    v["rms"] = have ? json(r.distances->rms) : json(nullptr);
    v["mrms"] = have ? json(r.distances->mrms) : json(nullptr);
    v["rms_relative"] = have ? json(r.distances->rms / r.distances->diagonal) : json(nullptr);
    v["mrms_relative"] = have ? json(r.distances->mrms / r.distances->diagonal) : json(nullptr);
  }
  v["reference_vertices"] = r.reference.vertices;
  v["distorted_vertices"] = r.distorted.vertices;
  v["seconds"] = r.seconds;
  v["error"] = ok ? json(nullptr) : json(r.error);
  v["warnings"] = r.warnings;  // a list (in CSV, one field)
  return v;
}

void put_number(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

}  // namespace

std::string_view version() { return TPDM_VERSION; }

std::string compare_json(const PairResult& r, const PairOptions& o, int threads, int indent, std::string_view extra) {
  json j = json::object();
  j["version"] = std::string(version());
  if (r.tpdm) {
    const CompareResult& c = *r.tpdm;
    j["tpdm"] = c.tpdm;
    j["score"] = c.score;
    j["ltpdm_p95"] = c.ltpdm_p95;
    j["ltpdm_max"] = c.ltpdm_max;
  }
  j["reference"] = mesh_json(r.reference);
  j["distorted"] = mesh_json(r.distorted);
  if (r.tpdm) {
    const CompareResult& c = *r.tpdm;
    j["radius"] = c.radius;
    j["epsilon"] = c.epsilon;
    j["mean_ball_vertices"] = c.mean_ball_vertices;
    j["misprojected_vertices"] = c.misprojected;
    if (o.compare.weld) j["welded_vertices"] = {{"reference", c.welded_reference}, {"distorted", c.welded_distorted}};
    json stats = json::object();
    if (r.ltpdm_summary) stats["ltpdm"] = summary_json(*r.ltpdm_summary);
    if (r.distance_summary) stats["distance"] = summary_json(*r.distance_summary);
    j["statistics"] = stats;
    j["stages"] = stages_json(c.seconds);
  }
  if (r.distances) j["distances"] = distance_json(*r.distances);
  if (r.msdm2)
    j["msdm2"] = {{"msdm2", r.msdm2->msdm2}, {"distorted_to_reference", r.msdm2->msdm2},
                  {"reference_to_distorted", std::isnan(r.msdm2->reverse) ? json(nullptr) : json(r.msdm2->reverse)},
                  {"symmetric", std::isnan(r.msdm2->symmetric) ? json(nullptr) : json(r.msdm2->symmetric)}};
  if (r.fmpd)
    j["fmpd"] = {{"fmpd", r.fmpd->fmpd},
                 {"unclamped", r.fmpd->unclamped},
                 {"global_roughness", {{"reference", r.fmpd->global_reference}, {"distorted", r.fmpd->global_distorted}}},
                 {"mean_roughness", {{"reference", r.fmpd->mean_reference}, {"distorted", r.fmpd->mean_distorted}}},
                 {"turning_point", r.fmpd->turning_point},
                 {"roughness_ceiling", r.fmpd->greatest}};
  j["seconds"] = r.seconds;
  j["threads"] = threads;
  j["options"] = options_json(o);
  j["warnings"] = r.warnings;
  if (!extra.empty()) {
    const json e = json::parse(extra);
    for (auto it = e.begin(); it != e.end(); ++it) j[it.key()] = it.value();
  }
  return dump(j, indent);
}

std::vector<std::string> pair_columns(const std::vector<std::string>& extra_columns,
                                      const std::vector<MetricKind>& metrics) {
  std::vector<std::string> c = {"reference", "distorted"};
  c.insert(c.end(), extra_columns.begin(), extra_columns.end());
  const json v = row_values(PairResult{}, metrics);
  for (auto it = v.begin(); it != v.end(); ++it) c.push_back(it.key());
  return c;
}

std::string pair_csv_header(const std::vector<std::string>& extra_columns, const std::vector<MetricKind>& metrics) {
  std::string out;
  for (const std::string& c : pair_columns(extra_columns, metrics)) out += (out.empty() ? "" : ",") + detail::csv_field(c);
  return out + "\n";
}

std::string pair_csv_row(const PairRow& row, const PairResult& r, const std::vector<MetricKind>& metrics) {
  std::string out = detail::csv_field(row.reference) + "," + detail::csv_field(row.distorted);
  for (const std::string& x : row.extra) out += "," + detail::csv_field(x);
  const json v = row_values(r, metrics);
  for (auto it = v.begin(); it != v.end(); ++it) {
    out += ',';
    if (it->is_number_float()) put_number(out, it->get<double>());
    else if (it->is_number()) out += it->dump();
    else if (it->is_string()) out += detail::csv_field(it->get<std::string>());
    else if (it->is_array()) {  // the warnings, separated by " | "
      std::string joined;
      for (const json& x : *it) joined += (joined.empty() ? "" : " | ") + x.get<std::string>();
      out += detail::csv_field(joined);
    }
  }
  return out + "\n";
}

std::string pair_json_line(const PairRow& row, const std::vector<std::string>& extra_columns, const PairResult& r,
                           const std::vector<MetricKind>& metrics) {
  json j = json::object();
  j["line"] = row.line;
  j["reference"] = row.reference;
  j["distorted"] = row.distorted;
  for (std::size_t k = 0; k < extra_columns.size() && k < row.extra.size(); ++k) j[extra_columns[k]] = row.extra[k];
  const json v = row_values(r, metrics);
  for (auto it = v.begin(); it != v.end(); ++it) j[it.key()] = it.value();
  return dump(j, -1) + "\n";
}

std::string json_array(const std::vector<std::string>& objects, int indent) {
  json a = json::array();
  for (const std::string& o : objects) a.push_back(json::parse(o));
  return dump(a, indent);
}

}  // namespace tpdm
