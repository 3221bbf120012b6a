#pragma once
//! The `"kind": "stability"` sweep (paper_fig4): the admissible (kv, kp) regions for several r in
//! closed form, checked against the numerical sup of |r H(jw)| over w and tau in (0, tau0].
//!
//! Sweep file (keys as in io/experiment_json.h; unknown keys are errors):
//!   name, kind = "stability", description (optional),
//!   r (list of ints >= 1), ka, hw, tau0 (numbers), point {kv, kp} (the gains to mark and check),
//!   check {grid [n_kv, n_kp], boundary_offset, w_min, w_max, n_w, n_tau} (all optional).
//! Writes, each atomically (temporary name in the same folder, then rename):
//!   out_dir/region.csv   polygon vertices of each r's region (r, vertex, kv, kp),
//!   out_dir/checks.csv   gain points per r (grid, near each boundary edge, the paper's point) with
//!                        both margins, the closed-form and exact verdicts, the numerical max |rH|
//!                        and whether the verdicts agree,
//!   out_dir/summary.json provenance (tool version, git commit, date), the sweep echoed, per-r
//!                        constants and the paper point's margins, the check counts,
//! then runs scripts/plot_fig4.py for out_dir/figures/fig4_stability_region.{png,svg}.

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace platoon {

//! How to run a stability sweep beyond what its file says.
struct StabilitySweepOptions {
  bool plot = true;                  //!< run the figure script after the data files
  std::filesystem::path source_dir;  //!< a folder holding scripts/, searched first; empty:
                                     //!< script_roots() (figure_script.h), the binary's first
  std::string python = "/usr/bin/python3";    //!< interpreter for the figure script
  const std::atomic<bool>* cancel = nullptr;  //!< when set, the figure script is stopped and
                                              //!< Cancelled thrown
};

//! Runs the sweep; throws ValidationError (naming the file and field) on a bad sweep, and
//! std::runtime_error when a file cannot be written or the figure script fails.
void run_stability_sweep(const nlohmann::json& sweep, const std::string& sweep_file,
                         const std::filesystem::path& out_dir,
                         const StabilitySweepOptions& options);

//! run_stability_sweep with the default options (plots with /usr/bin/python3).
void run_stability_sweep(const nlohmann::json& sweep, const std::string& sweep_file,
                         const std::filesystem::path& out_dir);

}  // namespace platoon
