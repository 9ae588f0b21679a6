// Run time against error: the verification samples re-run at several time steps, each reporting
// its error against the analytic answer and its cost (`rocklab bench --accuracy`).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace rl::cli {

// Runs the studies on the samples in `samples_dir` (samples/verify) and prints a table per study.
nlohmann::json run_accuracy_studies(const std::string& samples_dir, bool quick);

} // namespace rl::cli
