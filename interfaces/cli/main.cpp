// pinblast command line: a thin layer over the libraries.
//   exit 0: done; 1: I/O or internal error; 2: bad input (scene, option); 3: numerical failure.
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "interfaces/campaign/command.hpp"
#include "interfaces/output/progress.hpp"
#include "interfaces/output/writers.hpp"
#include "interfaces/hil/processes.hpp"
#include "interfaces/reduced/commands.hpp"
#include "interfaces/scene/scene_yaml.hpp"
#include "reduced/version.hpp"
#include "sim/run.hpp"

namespace fs = std::filesystem;
using namespace pinblast;

namespace {

constexpr int kExitIo = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNumerical = 3;

const char* kUsage = R"(pinblast - transport of granular material by pin-point gas blasts

usage:
  pinblast run SCENE [--set KEY=VALUE]... [--out DIR]
  pinblast campaign DESIGN --db FILE [--jobs N]
  pinblast calibrate --db FILE [--db FILE]... [--holdout FILE]... --out CALIBRATION.yaml
                     [--folds K] [--cells N] [--objective relative|absolute] [--hops N]
                     [--launch source|crater] [--reach-stops-at-previous-source]
                     [--plausibility-weight W]
  pinblast predict SCENE [--calibration FILE] [--set KEY=VALUE]... [--format text|csv]
                   [--sweep delay_s=LO:HI:N,pressure_pa=LO:HI:N]
  pinblast score CALIBRATION --db FILE [--db FILE]...
  pinblast hil CONFIG --seconds N --out DIR [--kill-controller-at S] [--restart-controller-at S]
  pinblast control CONFIG
  pinblast valve-sim CONFIG
  pinblast --help | --version

commands:
  run     run a scene file (YAML, SI units) with its model and write DIR:
            scene.yaml   the resolved scene (overrides applied): reruns it exactly
            series.csv   a row per output time (t_s, step, dt_s, mass_gas_kg, ...; every
                         column name ends in its unit)
            final.csv    a row per cell of the last state
            summary.yaml what the run did (also printed at the end)
            fields/      VTK snapshots (*.vtr) and the collection run.pvd for ParaView
          DIR must be absent, empty, or an earlier run's: its files are replaced; a folder
          holding anything else is refused (exit 2) and nothing in it is removed
  campaign  run every point of a design (YAML: base_scene, model, set, vary, sampling;
          see README) as its own process, each finished run committed at once to the
          SQLite database FILE with its parameters, resolved scene and metrics; the same
          command again resumes a stopped campaign (finished runs are kept, unfinished
          ones rerun); under mpirun the ranks share the runs and rank 0 writes FILE
  calibrate fit the reduced model's coefficients to the done runs of campaign databases
          minimising the rms relative error (or the error in kg/m: --objective absolute) by
          NLopt's global search, then Levenberg-Marquardt polishes and N basin hops (800),
          with K-fold cross-validation (5), scored on the held-out campaigns' runs; writes
          CALIBRATION.yaml with provenance; --launch crater throws each side of a crater
          from its own centre (default source: the whole crater from the source);
          --reach-stops-at-previous-source ends a crater's reach towards the previous
          cavity at that firing's source; --plausibility-weight W (0) penalises a
          transport above 0.99 of the layer between the sources where predict still answers
  predict the reduced model's transported mass, transport rate and ejection height for a
          scene in about a millisecond (default calibration: continuum.yaml in
          share/pinblast/calibration/ beside an installed pinblast, else in the source
          tree's reduced/calibration/); --sweep predicts a grid of delay and pressure, the energy following
          the pressure in the scene's charge chamber; a point beyond the calibration's box by
          more than half its width is refused (exit 2)
  score   a calibration's errors on the done runs of campaign databases of its full model
          and tray (a point with replicates: their mean), per point and in summary

options:
  --set KEY=VALUE   override a scene key, validated like the file, e.g. --set grid.nx=400
  --out DIR         output folder (default: out/<scene name>)
  --db FILE         campaign: the SQLite database (created, or resumed if it exists)
  --jobs N          campaign: runs at once (default: the core count)
  -h, --help        this text

exit codes: 0 done, 1 I/O error, 2 bad input, 3 numerical failure (the last good state is written)
)";

class Tee : public RunObserver {
 public:
  Tee(RunObserver& a, RunObserver& b) : a_(a), b_(b) {}
  void on_frame(const Frame& f) override {
    a_.on_frame(f);
    b_.on_frame(f);
  }
  void on_step(double t, long step, double dt) override {
    a_.on_step(t, step, dt);
    b_.on_step(t, step, dt);
  }
  void on_probes(double t, const std::vector<ProbeReading>& r) override {
    a_.on_probes(t, r);
    b_.on_probes(t, r);
  }

 private:
  RunObserver& a_;
  RunObserver& b_;
};

// The end of a run as a user reads it: how much moved, how fast, whether the layer has stopped,
// what was lost, and the wall time (to stdout; DIR/summary.yaml holds the same for scripts).
void print_summary(const RunSummary& sum, const Scene& scene, const std::string& out_dir) {
  std::printf("pinblast: %s to t = %.6g s: %ld steps in %.3f s wall time (%.3g cell-updates/s)\n",
              sum.ok ? "done" : "stopped by a numerical failure", sum.t, sum.steps, sum.wall_s,
              sum.wall_s > 0 ? static_cast<double>(sum.steps) * sum.cells / sum.wall_s : 0.0);
  if (sum.layer) {
    const LayerSummary& L = *sum.layer;
    const double width = scene.domain.thickness_m;
    if (L.measured) {
      std::printf(
          "  transported across x = %.4g m: %.4g kg/m (%.4g kg for the tray's %.4g m width, "
          "%.3g %% of the layer)\n",
          L.plane_x_m, L.transported_kg_per_m, L.transported_kg, width,
          L.mass_initial_kg > 0 ? 100.0 * L.transported_kg / L.mass_initial_kg : 0.0);
    } else {
      std::printf(
          "  transported: not measured (the plane is midway between the first two sources to "
          "fire; this scene has fewer)\n");
    }
    if (L.transport_rate_kg_per_s_per_m) {
      std::printf("  transport rate (transported / delay %.4g s): %.4g kg/(s m)\n",
                  scene.sources.delay_s, *L.transport_rate_kg_per_s_per_m);
    } else if (L.cycles > 1 && L.steady_rate_kg_per_s_per_m) {
      std::printf("  steady transport rate (over %d whole cycles after the first): %.4g kg/(s m)\n",
                  L.steady_cycles, *L.steady_rate_kg_per_s_per_m);
    } else if (L.cycles > 1) {
      std::printf("  steady transport rate: none yet (it needs the second cycle to have ended)\n");
    } else if (L.measured) {
      std::printf(
          "  transport rate: none yet (it is transported / delay once the second source "
          "has fired)\n");
    } else {
      std::printf("  transport rate: none (it needs two sources)\n");
    }
    std::printf("  solid lost through the boundaries: %.4g kg of %.4g kg (%.3g %%)\n", L.lost_kg,
                L.mass_initial_kg,
                L.mass_initial_kg > 0 ? 100.0 * L.lost_kg / L.mass_initial_kg : 0.0);
    // Settled is the kinetic-energy judgement over time; moving reads the last state only.
    const char* state = L.settled ? "settled" : L.moving ? "still moving" : "slow, not settled";
    std::printf(
        "  layer at the end: %s (kinetic energy %.3g J/m, peak %.3g J/m; solid speed over the "
        "cells with grains: mean %.3g m/s, max %.3g m/s)\n",
        state, L.kinetic_energy_solid_j_per_m, L.kinetic_energy_solid_peak_j_per_m,
        L.mean_speed_m_s, L.max_speed_m_s);
  }
  std::printf("  outputs: %s (numbers in full: %s)\n", out_dir.c_str(),
              (fs::path(out_dir) / "summary.yaml").c_str());
}

int usage_error(const std::string& what) {
  std::cerr << "pinblast: " << what << "\n(see pinblast --help)\n";
  return kExitBadInput;
}

int cmd_run(const std::vector<std::string>& args) {
  std::string scene_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--set" || a == "--out") {
      if (k + 1 >= args.size()) return usage_error(a + " needs a value");
      (a == "--set" ? overrides.emplace_back(args[k + 1]) : out_dir = args[k + 1]);
      ++k;
    } else if (a.rfind("--set=", 0) == 0) {
      overrides.push_back(a.substr(6));
    } else if (a.rfind("--out=", 0) == 0) {
      out_dir = a.substr(6);
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown option '" + a + "'");
    } else if (scene_path.empty()) {
      scene_path = a;
    } else {
      return usage_error("one scene file only (got '" + scene_path + "' and '" + a + "')");
    }
  }
  if (scene_path.empty()) return usage_error("run needs a SCENE file");

  Scene scene;
  try {
    scene = load_scene(scene_path, overrides);
  } catch (const SceneError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (out_dir.empty()) out_dir = (fs::path("out") / fs::path(scene_path).stem()).string();

  try {
    prepare_output_folder(out_dir);
  } catch (const OutputFolderError& e) {
    std::cerr << "pinblast: --out " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitIo;
  }
  try {
    write_file_atomic(fs::path(out_dir) / "scene.yaml", emit_scene(scene));
    if (scene.model == Model::reduced) return reduced::run_reduced_scene(scene, out_dir);
    OutputWriter writer(out_dir, scene.output.fields);
    ProgressReporter progress(scene.time.end_s, stderr);
    Tee both(writer, progress);
    const RunSummary sum = run_scene(scene, both);
    progress.finish();
    write_file_atomic(fs::path(out_dir) / "summary.yaml", format_summary_yaml(sum, scene));
    print_summary(sum, scene, out_dir);
    if (!sum.ok) {
      const NumericalFailure& f = *sum.failure;
      std::fprintf(stderr,
                   "pinblast: numerical failure at t = %.9g s, step %ld, cell (%d, %d): %s = %.6g; "
                   "last good state (t = %.9g s) written to %s\n",
                   f.t, f.step, f.i, f.j, f.field.c_str(), f.value, sum.t, out_dir.c_str());
      return kExitNumerical;
    }
    if (sum.t < scene.time.end_s && sum.layer && sum.layer->settled && scene.time.stop_when_settled)
      std::fprintf(stderr,
                   "pinblast: settled at t = %.9g s (time.stop_when_settled), before time.end_s = "
                   "%.9g s\n",
                   sum.t, scene.time.end_s);
    else if (sum.t < scene.time.end_s)
      std::fprintf(
          stderr,
          "pinblast: time.max_steps = %ld reached at t = %.9g s, before time.end_s = %.9g s\n",
          scene.time.max_steps, sum.t, scene.time.end_s);
  } catch (const std::exception& e) {
    std::cerr << "pinblast: " << e.what() << "\n";
    return kExitIo;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return kExitBadInput;
  }
  const std::string cmd = args.front();
  args.erase(args.begin());
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (cmd == "--version" || cmd == "version") {
    std::cout << "pinblast " << pinblast::kVersion << " (" << PINBLAST_CODE_VERSION << ")\n";
    return 0;
  }
  if (cmd == "run" || cmd == "campaign" || cmd == "calibrate" || cmd == "predict" ||
      cmd == "score") {
    for (const auto& a : args) {
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
    }
    if (cmd == "calibrate") return reduced::calibrate_command(args);
    if (cmd == "predict") return reduced::predict_command(args);
    if (cmd == "score") return reduced::score_command(args);
    return cmd == "run" ? cmd_run(args) : campaign_command(args);
  }
  if (cmd == "control") return hil::control_command(args);
  if (cmd == "valve-sim") return hil::valve_sim_command(args);
  if (cmd == "hil") return hil::hil_command(args);
  return usage_error("unknown command '" + cmd + "'");
}
