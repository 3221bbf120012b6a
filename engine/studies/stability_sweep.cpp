#include "studies/stability_sweep.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/version.h"
#include "io/atomic_file.h"
#include "io/provenance.h"
#include "io/stability_json.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "stability/string_stability_region.h"
#include "stability/transfer_function.h"
#include "sweep/output/figure_script.h"

namespace platoon {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// A numerical maximum of |r H| above 1 by more than this fails; r H(0) = 1 exactly.
constexpr double kRhTolerance = 1e-9;

struct Config {
  std::string name;
  std::vector<int> r;
  double ka = 0, hw_s = 0, tau0_s = 0;
  double kv = 0, kp = 0;          // the point to mark and check
  int n_kv = 15, n_kp = 15;       // check grid around each region
  double boundary_offset = 0.02;  // fraction of the region's size, normal to each edge
  RhGrid grid;
};

[[noreturn]] void fail(const std::string& file, const std::string& field, const json& value,
                       const std::string& allowed) {
  throw ValidationError(fmt::format("{}: field `{}` = {}: {}", file, field,
                                    value.is_null() ? std::string("(missing)") : value.dump(),
                                    allowed));
}

void check_keys(const json& j, const std::set<std::string>& allowed, const std::string& file,
                const std::string& prefix) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key()))
      fail(file, prefix + it.key(), it.value(), "unknown field of a stability sweep");
}

double number(const json& j, const std::string& key, const std::string& file,
              const std::string& path, bool required, double fallback) {
  if (!j.contains(key)) {
    if (required) fail(file, path, json(), "required number");
    return fallback;
  }
  const json& v = j.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) fail(file, path, v, "must be a number");
  return v.get<double>();
}

int integer(const json& j, const std::string& key, const std::string& file, const std::string& path,
            int fallback, int min_value) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() < min_value || v.get<long long>() > 1000000)
    fail(file, path, v, fmt::format("must be an integer in [{}, 1000000]", min_value));
  return v.get<int>();
}

Config parse_config(const json& s, const std::string& file) {
  if (!s.is_object()) fail(file, "(top level)", s, "a stability sweep must be a JSON object");
  check_keys(s,
             {"name", "kind", "description", "comment", "outputs", "r", "ka", "hw", "tau0", "point",
              "check"},
             file, "");
  Config c;
  if (!s.contains("kind") || s.at("kind") != "stability")
    fail(file, "kind", s.value("kind", json()), "must be \"stability\"");
  if (s.contains("name")) {
    if (!s.at("name").is_string()) fail(file, "name", s.at("name"), "must be a string");
    c.name = s.at("name").get<std::string>();
  } else {
    c.name = fs::path(file).stem().string();
  }
  if (!s.contains("r") || !s.at("r").is_array() || s.at("r").empty())
    fail(file, "r", s.value("r", json()), "must be a non-empty list of integers >= 1");
  for (std::size_t i = 0; i < s.at("r").size(); ++i) {
    const json& v = s.at("r")[i];
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 100)
      fail(file, fmt::format("r[{}]", i), v, "must be an integer in [1, 100]");
    c.r.push_back(v.get<int>());
  }
  c.ka = number(s, "ka", file, "ka", true, 0);
  if (!(c.ka > 0)) fail(file, "ka", s.at("ka"), "must be > 0");
  c.hw_s = number(s, "hw", file, "hw", true, 0);
  if (!(c.hw_s > 0)) fail(file, "hw", s.at("hw"), "must be > 0 (seconds)");
  c.tau0_s = number(s, "tau0", file, "tau0", true, 0);
  if (!(c.tau0_s > 0)) fail(file, "tau0", s.at("tau0"), "must be > 0 (seconds)");

  if (!s.contains("point") || !s.at("point").is_object())
    fail(file, "point", s.value("point", json()), "must be an object {kv, kp}");
  const json& p = s.at("point");
  check_keys(p, {"kv", "kp"}, file, "point.");
  c.kv = number(p, "kv", file, "point.kv", true, 0);
  c.kp = number(p, "kp", file, "point.kp", true, 0);
  if (!(c.kv >= 0)) fail(file, "point.kv", p.at("kv"), "must be >= 0 (1/s)");
  if (!(c.kp >= 0)) fail(file, "point.kp", p.at("kp"), "must be >= 0 (1/s^2)");

  if (s.contains("check")) {
    const json& k = s.at("check");
    if (!k.is_object()) fail(file, "check", k, "must be an object");
    check_keys(k, {"grid", "boundary_offset", "w_min", "w_max", "n_w", "n_tau"}, file, "check.");
    if (k.contains("grid")) {
      const json& g = k.at("grid");
      if (!g.is_array() || g.size() != 2 || !g[0].is_number_integer() ||
          !g[1].is_number_integer() || g[0].get<long long>() < 2 || g[1].get<long long>() < 2 ||
          g[0].get<long long>() > 1000 || g[1].get<long long>() > 1000)
        fail(file, "check.grid", g, "must be [n_kv, n_kp], integers in [2, 1000]");
      c.n_kv = g[0].get<int>();
      c.n_kp = g[1].get<int>();
    }
    c.boundary_offset = number(k, "boundary_offset", file, "check.boundary_offset", false, 0.02);
    if (!(c.boundary_offset > 0 && c.boundary_offset < 0.5))
      fail(file, "check.boundary_offset", k.at("boundary_offset"), "must be in (0, 0.5)");
    c.grid.w_min_rad_s = number(k, "w_min", file, "check.w_min", false, c.grid.w_min_rad_s);
    c.grid.w_max_rad_s = number(k, "w_max", file, "check.w_max", false, c.grid.w_max_rad_s);
    if (!(c.grid.w_min_rad_s > 0)) fail(file, "check.w_min", k.at("w_min"), "must be > 0 (rad/s)");
    if (!(c.grid.w_max_rad_s > c.grid.w_min_rad_s))
      fail(file, "check.w_max", k.at("w_max"), "must be > check.w_min (rad/s)");
    c.grid.n_w = integer(k, "n_w", file, "check.n_w", c.grid.n_w, 16);
    c.grid.n_tau = integer(k, "n_tau", file, "check.n_tau", c.grid.n_tau, 1);
  }
  return c;
}

struct CheckPoint {
  int r = 1;
  std::string category;  // grid | boundary_in | boundary_out | paper_point
  std::string edge;      // line1 | line2 | kv=0 | kp=0 for boundary points, else empty
  double kv = 0, kp = 0;
  RegionMargins margins;
  bool inside_region = false, inside_exact = false;
  RhPeak peak;
  bool numeric_pass = false;
};

std::string edge_name(const StabilityRegion& s, double kv, double kp) {
  const RegionMargins m = region_margins(s, kv, kp);
  if (std::abs(m.lhs1 - 1.0) < 1e-9) return "line1";
  if (std::abs(m.lhs2 - 1.0) < 1e-9) return "line2";
  if (std::abs(kv) < 1e-12) return "kv=0";
  if (std::abs(kp) < 1e-12) return "kp=0";
  return "unknown";
}

std::vector<CheckPoint> check_points(const Config& c, int r, const StabilityRegion& s) {
  std::vector<CheckPoint> pts;
  const auto poly = region_polygon(s);
  double kv_lo = 0, kv_hi = 1.5, kp_lo = 0, kp_hi = 0.5;  // an empty region: a generic box
  if (!poly.empty()) {
    kv_lo = kv_hi = poly[0][0];
    kp_lo = kp_hi = poly[0][1];
    for (const auto& v : poly) {
      kv_lo = std::min(kv_lo, v[0]);
      kv_hi = std::max(kv_hi, v[0]);
      kp_lo = std::min(kp_lo, v[1]);
      kp_hi = std::max(kp_hi, v[1]);
    }
    const double pv = 0.5 * (kv_hi - kv_lo), pp = 0.5 * (kp_hi - kp_lo);
    kv_lo = std::max(0.0, kv_lo - pv);
    kv_hi += pv;
    kp_lo = std::max(0.0, kp_lo - pp);
    kp_hi += pp;
  }
  // Grid: cell centres, so no point sits on kp = 0 or kv = 0.
  for (int i = 0; i < c.n_kv; ++i)
    for (int j = 0; j < c.n_kp; ++j) {
      CheckPoint p;
      p.r = r;
      p.category = "grid";
      p.kv = kv_lo + (kv_hi - kv_lo) * (i + 0.5) / c.n_kv;
      p.kp = kp_lo + (kp_hi - kp_lo) * (j + 0.5) / c.n_kp;
      pts.push_back(p);
    }
  // Near each edge: its midpoint moved along the normal, into and out of the region.
  const double size = std::max(kv_hi - kv_lo, kp_hi - kp_lo) / 2.0;  // undo the padding
  for (std::size_t e = 0; e < poly.size(); ++e) {
    const auto& a = poly[e];
    const auto& b = poly[(e + 1) % poly.size()];
    const double mx = (a[0] + b[0]) / 2, my = (a[1] + b[1]) / 2;
    const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
    if (len <= 0) continue;
    const double nx = -dy / len, ny = dx / len;  // inward for a counter-clockwise polygon
    const std::string edge = edge_name(s, mx, my);
    for (int sign : {+1, -1}) {
      CheckPoint p;
      p.r = r;
      p.category = sign > 0 ? "boundary_in" : "boundary_out";
      p.edge = edge;
      p.kv = mx + sign * c.boundary_offset * size * nx;
      p.kp = my + sign * c.boundary_offset * size * ny;
      if (p.kv < 0 || p.kp < 0) continue;  // negative gains are outside by definition
      pts.push_back(p);
    }
  }
  CheckPoint p;
  p.r = r;
  p.category = "paper_point";
  p.kv = c.kv;
  p.kp = c.kp;
  pts.push_back(p);

  for (CheckPoint& q : pts) {
    q.margins = region_margins(s, q.kv, q.kp);
    q.inside_region = inside(s, q.kv, q.kp);
    q.inside_exact = inside_exact(s, q.kv, q.kp);
    q.peak = max_rh(ControllerGains{r, c.ka, q.kv, q.kp, c.hw_s}, c.tau0_s, c.grid);
    q.numeric_pass = q.peak.hurwitz && q.peak.max_rh <= 1.0 + kRhTolerance;
  }
  return pts;
}

const char* yes(bool b) {
  return b ? "true" : "false";
}

fs::path find_plot_script(const StabilitySweepOptions& o, const std::string& sweep_file) {
  const fs::path rel = fs::path("scripts") / "plot_fig4.py";
  std::error_code ec;
  if (!o.source_dir.empty() && fs::is_regular_file(o.source_dir / rel, ec))
    return fs::absolute(o.source_dir / rel, ec);
  return find_source_file(sweep_file, rel).value_or(fs::path());
}

}  // namespace

void run_stability_sweep(const json& sweep, const std::string& sweep_file, const fs::path& out_dir,
                         const StabilitySweepOptions& options) {
  const Config c = parse_config(sweep, sweep_file);
  RunInfo run = start_run(0, 1);  // no randomness here: seed 0, one thread
  fs::create_directories(out_dir);

  std::string region_csv = "r,vertex,kv,kp\n";
  std::string checks_csv =
      "r,category,edge,kv,kp,lhs1,lhs2,inside_region,inside_exact,max_rh,w_rad_s,tau_s,hurwitz,"
      "numeric_pass,region_agrees,sufficiency_holds,exact_agrees\n";
  json per_r = json::array();
  std::size_t n_checks = 0, n_region_disagree = 0, n_sufficiency_fail = 0, n_exact_disagree = 0;

  for (int r : c.r) {
    const StabilityRegion s = admissible_region(r, c.ka, c.hw_s, c.tau0_s);
    const auto poly = region_polygon(s);
    for (std::size_t v = 0; v < poly.size(); ++v)
      region_csv += fmt::format("{},{},{:.12g},{:.12g}\n", r, v, poly[v][0], poly[v][1]);

    const auto pts = check_points(c, r, s);
    std::size_t disagree = 0, suff_fail = 0, exact_disagree = 0;
    json paper;
    for (const CheckPoint& p : pts) {
      const bool agrees = p.inside_region == p.numeric_pass;
      const bool sufficiency = !p.inside_region || p.numeric_pass;
      const bool exact_agrees = p.inside_exact == p.numeric_pass;
      disagree += !agrees;
      suff_fail += !sufficiency;
      exact_disagree += !exact_agrees;
      checks_csv += fmt::format(
          "{},{},{},{:.12g},{:.12g},{:.12g},{:.12g},{},{},{:.15g},{:.8g},{:.8g},{},{},{},{},{}\n",
          p.r, p.category, p.edge, p.kv, p.kp, p.margins.lhs1, p.margins.lhs2, yes(p.inside_region),
          yes(p.inside_exact), p.peak.max_rh, p.peak.w_rad_s, p.peak.tau_s, yes(p.peak.hurwitz),
          yes(p.numeric_pass), yes(agrees), yes(sufficiency), yes(exact_agrees));
      if (p.category == "paper_point")
        paper = {{"kv", p.kv},
                 {"kp", p.kp},
                 {"lhs1", p.margins.lhs1},
                 {"lhs2", p.margins.lhs2},
                 {"inside_region", p.inside_region},
                 {"inside_exact", p.inside_exact},
                 {"max_rh", p.peak.max_rh},
                 {"max_rh_w_rad_s", p.peak.w_rad_s},
                 {"max_rh_tau_s", p.peak.tau_s},
                 {"numeric_pass", p.numeric_pass}};
    }
    n_checks += pts.size();
    n_region_disagree += disagree;
    n_sufficiency_fail += suff_fail;
    n_exact_disagree += exact_disagree;

    json entry = region_to_json(s);
    entry.update({{"r", r},
                  {"paper_point", paper},
                  {"checks", pts.size()},
                  {"region_disagreements", disagree},
                  {"sufficiency_failures", suff_fail},
                  {"exact_disagreements", exact_disagree}});
    per_r.push_back(std::move(entry));

    spdlog::info(
        "stability r={}: region {} (kta={:.3g}, htw={:.3g} s); point ({}, {}) {}: "
        "lhs1={:.4f} (<= 1), lhs2={:.4f} (>= 1), max|rH|={:.6f}",
        r, s.nonempty ? "non-empty" : "EMPTY", s.kta, s.htw, c.kv, c.kp,
        paper.value("inside_region", false) ? "inside" : "outside", paper.value("lhs1", 0.0),
        paper.value("lhs2", 0.0), paper.value("max_rh", 0.0));
    if (suff_fail > 0)
      spdlog::warn("stability r={}: {} points inside the region fail the numerical check", r,
                   suff_fail);
    if (exact_disagree > 0)
      spdlog::warn(
          "stability r={}: {} points where the exact condition and the numerical check "
          "disagree (grid too coarse near the boundary?)",
          r, exact_disagree);
  }

  write_file_atomically((out_dir / "region.csv").string(), region_csv);
  write_file_atomically((out_dir / "checks.csv").string(), checks_csv);

  json figures = {{"status", "skipped"}, {"files", json::array()}};
  std::string plot_error;
  bool no_matplotlib = false;
  if (options.plot) {
    const fs::path script = find_plot_script(options, sweep_file);
    if (script.empty()) {
      plot_error =
          "scripts/plot_fig4.py not found beside the binary (share/platoon/scripts/; "
          "$PLATOON_SOURCE_DIR overrides)";
    } else {
      const int rc =
          run_program({options.python, script.string(), out_dir.string()}, options.cancel);
      if (rc == kProgramCancelled) throw Cancelled();
      if (rc == kScriptLacksMatplotlib) {
        spdlog::warn("{}: matplotlib not found: no figures drawn (install python3-matplotlib)",
                     script.string());
        no_matplotlib = true;
      } else if (rc != 0) {
        plot_error = fmt::format("{} {} {} exited with status {}", options.python, script.string(),
                                 out_dir.string(), rc);
      }
    }
    if (no_matplotlib) {
      figures = {{"status", "skipped"}, {"message", "no matplotlib"}, {"files", json::array()}};
    } else if (plot_error.empty()) {
      figures = {
          {"status", "written"},
          {"files", {"figures/fig4_stability_region.png", "figures/fig4_stability_region.svg"}}};
    } else {
      figures = {{"status", "failed"}, {"message", plot_error}, {"files", json::array()}};
    }
  }

  finish_run(run);
  const json summary = {{"kind", "stability"},
                        {"name", c.name},
                        {"tool_version", tool_version()},
                        {"git_commit", git_commit()},
                        {"schema_version", kSchemaVersion},
                        {"model_version", kModelVersion},
                        {"date", iso8601_utc(run.finished)},
                        {"provenance", provenance_to_json(run)},
                        {"sweep_file", sweep_file},
                        {"sweep", sweep},
                        {"rh_tolerance", kRhTolerance},
                        {"frequency_grid",
                         {{"w_min_rad_s", c.grid.w_min_rad_s},
                          {"w_max_rad_s", c.grid.w_max_rad_s},
                          {"n_w", c.grid.n_w},
                          {"n_tau", c.grid.n_tau}}},
                        {"regions", per_r},
                        {"checks",
                         {{"points", n_checks},
                          {"region_disagreements", n_region_disagree},
                          {"sufficiency_failures", n_sufficiency_fail},
                          {"exact_disagreements", n_exact_disagree}}},
                        {"files", {"region.csv", "checks.csv", "summary.json"}},
                        {"figures", figures}};
  write_file_atomically((out_dir / "summary.json").string(), summary.dump(2) + "\n");
  spdlog::info(
      "stability sweep {}: {} checks, {} where the region's verdict differs from the "
      "numerical one (the region is only sufficient), {} sufficiency failures; wrote {}",
      c.name, n_checks, n_region_disagree, n_sufficiency_fail, out_dir.string());
  if (!plot_error.empty()) throw std::runtime_error("figure for Fig. 4 failed: " + plot_error);
}

void run_stability_sweep(const json& sweep, const std::string& sweep_file,
                         const fs::path& out_dir) {
  run_stability_sweep(sweep, sweep_file, out_dir, StabilitySweepOptions{});
}

}  // namespace platoon
