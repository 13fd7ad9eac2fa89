// fzm-arm-loop: runs a scenario with the arm controller in one process (no
// DDS) and prints the result, or a per-step trace with --trace. A tuning aid.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "closed_loop.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::printf(
        "usage: fzm-arm-loop SCENARIO [--params FILE] [--no-propagation] [--distal-rules FORM]\n"
        "       [--propagation-range M] [--scan-horizon M] [--trace]\n"
        "FORM: one_input, conjunctive or conjunctive_as_own (docs/arm.md); --propagation-range M\n"
        "replaces the file's propagation_range_m (0: no gate); --scan-horizon M replaces every\n"
        "arm's scan_horizon_m of the scenario\n");
    return argc < 2 ? 2 : 0;
  }
  std::string config = fzm::arm::default_params_file().string();
  bool propagation = true, trace = false;
  const char* distal_rules = nullptr;
  double scan_horizon_m = 0.0;        // 0: the scenario's
  double propagation_range_m = -1.0;  // < 0: the file's
  for (int i = 2; i < argc; ++i) {
    if ((std::strcmp(argv[i], "--params") == 0 || std::strcmp(argv[i], "--config") == 0) && i + 1 < argc)
      config = argv[++i];
    else if (std::strcmp(argv[i], "--no-propagation") == 0)
      propagation = false;
    else if (std::strcmp(argv[i], "--trace") == 0)
      trace = true;
    else if (std::strcmp(argv[i], "--distal-rules") == 0 && i + 1 < argc)
      distal_rules = argv[++i];
    else if (std::strcmp(argv[i], "--propagation-range") == 0 && i + 1 < argc)
      propagation_range_m = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--scan-horizon") == 0 && i + 1 < argc)
      scan_horizon_m = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "fzm-arm-loop: unknown or incomplete option %s\n", argv[i]);
      return 2;
    }
  }
  try {
    fzm::arm::ArmParams p = fzm::arm::load_params(config);
    if (!propagation) p.propagation = false;
    if (propagation_range_m >= 0.0) p.propagation_range_m = propagation_range_m;
    if (distal_rules) {
      if (std::strcmp(distal_rules, "conjunctive") == 0)
        p.distal_rules = fzm::arm::DistalRules::kConjunctive;
      else if (std::strcmp(distal_rules, "conjunctive_as_own") == 0)
        p.distal_rules = fzm::arm::DistalRules::kConjunctiveAsOwn;
      else if (std::strcmp(distal_rules, "one_input") == 0)
        p.distal_rules = fzm::arm::DistalRules::kOneInput;
      else
        throw std::invalid_argument(
            std::string("--distal-rules: expected one_input, conjunctive or conjunctive_as_own, got ") +
            distal_rules);
    }
    const auto tracer = [&](std::uint64_t k, const std::vector<double>& q,
                            const std::vector<fzm::arm::LinkSense>& s, const fzm::arm::StepOutput& out,
                            std::span<const fzm::arm::UnitTrace> tr) {
      if (!trace) return;
      std::printf("%5llu q=(%6.1f %6.1f %6.1f)", static_cast<unsigned long long>(k), q[0] * 57.3, q[1] * 57.3,
                  q[2] * 57.3);
      for (std::size_t j = 0; j < s.size(); ++j) {
        std::printf(" d%zu=(%5.2f %5.2f)", j + 1, s[j].left_detected ? s[j].left_m : -9.99,
                    s[j].right_detected ? s[j].right_m : 9.99);
      }
      for (std::size_t j = 0; j < tr.size(); ++j)
        std::printf(" t%zu=%5.2f+%5.2f", j + 1, tr[j].left, tr[j].right);
      std::printf(" %s %.3f\n", fzm::arm::to_string(out.state), out.distance_rad);
    };
    const auto r = fzm::arm::testing::run_closed_loop(argv[1], p, tracer, scan_horizon_m);
    std::printf(
        "goals_met=%d steps=%llu collisions=%u min_clearance=%.4f final_distance=%.4f state=%s hash=%s\n",
        r.goals_met, static_cast<unsigned long long>(r.steps), r.collisions, r.min_clearance_m,
        r.final_distance_rad, fzm::arm::to_string(r.final_state), r.state_hash.c_str());
    return r.goals_met && r.collisions == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-arm-loop: %s\n", e.what());
    return 2;
  }
}
