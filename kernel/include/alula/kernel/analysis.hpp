// Running the analysis a config asks for.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "alula/kernel/builder.hpp"

namespace alula::kernel {

struct AnalysisResult {
  bool ok = true;
  int interrupted = 0;   // the signal (SIGINT, SIGTERM) that stopped it after a step
  std::string reason;    // why it failed, or where it was interrupted
  nlohmann::json where;  // when and where (time, lambda, instance)
  nlohmann::json statistics = nlohmann::json::object();
  nlohmann::json final_probes = nlohmann::json::object();
  nlohmann::json details;  // analysis-specific section of summary.json
};

AnalysisResult run_analysis(BuiltModel& b, const std::filesystem::path& dir);

// "check": every residual and Jacobian once at the reference state.
AnalysisResult run_check(BuiltModel& b, const std::filesystem::path& dir);
// "static": Newton with load stepping (static_analysis.cpp).
AnalysisResult run_static(BuiltModel& b, const std::filesystem::path& dir);
// The same with the given settings, leaving the converged state in final_state (the
// eigenanalysis about a static equilibrium).
AnalysisResult run_static(BuiltModel& b, const StaticSettings& settings,
                          const std::filesystem::path& dir, State& final_state);
// "dynamic": IDA (dynamic_analysis.cpp), or generalized-alpha when the settings ask
// (alpha_dynamic_analysis.cpp).
AnalysisResult run_dynamic(BuiltModel& b, const std::filesystem::path& dir);
AnalysisResult run_dynamic_generalized_alpha(BuiltModel& b,
                                             const std::filesystem::path& dir);
// "eigen": undamped modes about the reference (eigen_analysis.cpp).
AnalysisResult run_eigen(BuiltModel& b, const std::filesystem::path& dir);

}  // namespace alula::kernel
