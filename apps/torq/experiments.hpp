#pragma once
// The experiments of `torq experiment` (paper sec. V), one file each. Each schedules its
// runs, reads back what they wrote and writes DIR/NAME.csv, DIR/NAME.md and its figures.
#include "experiment_support.hpp"

namespace torq::cli {

void run_table1_experiment(const ExperimentContext& context);
void run_table2_experiment(const ExperimentContext& context);
void run_rmse_experiment(const ExperimentContext& context);
void run_minimization_experiment(const ExperimentContext& context);
void run_simulation_experiment(const ExperimentContext& context);

}  // namespace torq::cli
