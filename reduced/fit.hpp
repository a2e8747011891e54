// The reduced model's coefficients fitted with NLopt to full runs, with k-fold cross-validation,
// and scored on held-out runs (`pinblast calibrate`).
#pragma once

#include <string>
#include <vector>

#include "reduced/calibration.hpp"

namespace pinblast::reduced {

// One point of a campaign: its inputs and the transported mass its full run ended with, or the
// mean over its replicates (their inputs' mean, their values' mean and spread).
struct Sample {
  std::string run_id;  // the first of its runs
  Operating op;
  double full_kg_per_m = 0.0;
  int runs = 1;
  double spread_kg_per_m = 0.0;  // the runs' sample standard deviation (0 for one run)
};

struct TrainingSet {
  std::string source_model;
  std::string campaign_hash;  // the campaigns' design hashes, joined by '+'
  Tray tray;
  double read_after_last_firing_s = 0.0;  // 0: settled
  std::vector<Sample> samples;
  int failed = 0;  // runs recorded failed, left out
};

struct FitOptions {
  Objective objective = Objective::relative;
  int folds = 5;
  int global_evaluations = 8000;  // of the global search (NLopt's GN_CRS2_LM)
  int local_evaluations = 500;    // per Levenberg-Marquardt polish
  int starts = 8;                 // polishes from the global search's best, then from seeded points
  int hops = 800;                 // basin hops from the best point
  double hop_size = 0.05;         // their normal step per coefficient, on its [0, 1] scale
  int hop_patience = 100;         // hops in a row without a gain of a thousandth: a new chain
  int threads = 0;  // refinements of the folds and the final fit side by side (0: a core
                    // each); the answer does not depend on it
  // The model's settings the coefficients are fitted for (cells, launch, reach); its read time
  // is the training set's.
  Settings settings;
  // > 0: the fit also penalises, by this weight, each ratio above 0.99 of the transport to the
  // layer between the sources at the plausibility probes (below).
  double plausibility_weight = 0.0;
};

// Where `predict` still answers and a transport is likeliest to pass the layer between the
// sources: each distinct tray and layer of the samples with the pressure and the energy from the
// box's top to the top of its margin (0, 1/3, 2/3 and all of the way, together), at the box's
// shortest delay, 0.75, 0.5 and 0.3 of it and the margin's shortest (at least 1 ms).
std::vector<Operating> plausibility_probes(const std::vector<Sample>& samples, const Box& box);

// The errors of a model on samples; per_point receives the predictions when given.
Errors score(const Model& model, const std::vector<Sample>& samples,
             std::vector<double>* predictions = nullptr);

// Fits the coefficients on `train` (a global search, then Levenberg-Marquardt polishes and basin
// hops: fit.cpp), cross-validates by `folds` folds, and scores `holdout` when given.
Calibration calibrate(const TrainingSet& train, const TrainingSet* holdout,
                      const FitOptions& options);

}  // namespace pinblast::reduced
