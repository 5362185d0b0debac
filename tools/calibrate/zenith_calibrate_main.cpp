// zenith-calibrate: the mount as built from tracking runs (docs/calibration.md).
//   zenith-calibrate fit [--acu FILE] [--out FILE] [--fit identified|default] PATH...
// Each PATH is a bench telemetry.csv or a folder searched for them (a results folder). Each
// accepted conical-scan period is a sighting (telemetry_sightings.hpp); the fit starts from the
// nominal mount on the alignment of the controller's acu.yaml and writes calibration.yaml.
// Exit status: 0 written, 2 bad input (a file, a column, too few sightings, a set the sightings
// do not determine), 1 anything else.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "controller/calibration/calibration_file.hpp"
#include "controller/calibration/calibration_fit.hpp"
#include "controller/config/acu_config.hpp"
#include "tools/calibrate/telemetry_sightings.hpp"
#include "tools/cli/parse_command_line.hpp"
#include "tools/config/yaml_reader.hpp"

namespace {

namespace fs = std::filesystem;
namespace cal = zenith::ctl::calibration;
using zenith::ctl::rad_to_deg;

struct Options {
  std::vector<std::string> paths;
  std::string acu, out = "calibration.yaml", fit = "identified", report;
  double prior_sigma = 1.0, sighting_sigma_deg = 0.03;
  zenith::calibrate::SightingOptions sightings;
};

std::vector<fs::path> telemetry_files(const std::vector<std::string>& paths) {
  std::vector<fs::path> out;
  for (const std::string& p : paths) {
    if (fs::is_regular_file(p)) {
      out.emplace_back(p);
      continue;
    }
    if (!fs::is_directory(p)) throw std::invalid_argument(p + ": no such file or folder");
    std::vector<fs::path> found;
    for (const auto& e : fs::recursive_directory_iterator(p)) {
      if (e.is_regular_file() && e.path().filename() == "telemetry.csv") found.push_back(e.path());
    }
    if (found.empty()) throw std::invalid_argument(p + ": no telemetry.csv in it");
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

void print_fit(const cal::FitResult& r, bool named_set) {
  const auto catalogue = cal::parameters();
  std::printf("RMS of the sightings: %.4f° before, %.4f° after (%d iterations)\n",
              rad_to_deg(r.rms_before_rad), rad_to_deg(r.rms_after_rad), r.iterations);
  if (named_set) {
    for (std::size_t k = 0; k < r.fitted.size(); ++k) {
      std::printf("  %-34s %+.6g %s ± %.2g\n", catalogue[r.fitted[k]].name.c_str(), r.values[k],
                  catalogue[r.fitted[k]].unit.c_str(), r.standard_errors[k]);
    }
  }
  const auto& sv = r.fitted_set.singular_values;
  std::printf(
      "identifiability: %zu of %zu combinations fitted, singular values %.2g to %.2g of "
      "the largest\n",
      r.fitted.size() - r.fitted_set.unidentified.size(), r.fitted.size(),
      sv.empty() ? 0.0 : sv.front(), sv.empty() ? 0.0 : sv.back());
  // Exact ones (below 1e-9) are the model's gauge: where the platforms sit, not how they turn.
  int exact = 0;
  for (const cal::Combination& c : r.fitted_set.unidentified) {
    if (c.singular_value < 1e-9) {
      ++exact;
      continue;
    }
    cal::Combination top = c;
    if (top.weights.size() > 4) top.weights.resize(4);
    std::printf("  left at nominal (%.1e): %s%s\n", c.singular_value, cal::describe(top).c_str(),
                c.weights.size() > 4 ? " + ..." : "");
  }
  if (exact > 0) {
    std::printf("  left at nominal: %d combinations no pointing depends on (docs/calibration.md)\n",
                exact);
  }
}

int run_fit(const Options& o) {
  // The bench's `calibration: run` keeps the report beside the calibration it explains.
  if (!o.report.empty() && std::freopen(o.report.c_str(), "w", stdout) == nullptr) {
    throw std::invalid_argument("--report " + o.report + ": cannot write it");
  }
  const std::vector<fs::path> files = telemetry_files(o.paths);
  const fs::path acu_path =
      o.acu.empty() ? files.front().parent_path() / "acu.yaml" : fs::path(o.acu);
  const zenith::ctl::AcuConfig acu = fs::exists(acu_path) || !o.acu.empty()
                                         ? zenith::ctl::load_acu_config(acu_path)
                                         : zenith::ctl::default_acu_config();
  std::vector<cal::Sighting> sightings;
  zenith::calibrate::SightingOptions sighting_options = o.sightings;
  sighting_options.alignment = acu.control.alignment;
  for (const fs::path& f : files) {
    zenith::calibrate::SightingStats stats;
    const auto some = zenith::calibrate::sightings_from_telemetry(
        zenith::calibrate::CsvTable::read(f), sighting_options, stats);
    // Below a folder given: the path from it (the run's name), not where the folder was.
    const fs::path shown = o.paths.size() == 1 && fs::is_directory(o.paths.front())
                               ? f.lexically_relative(o.paths.front())
                               : f;
    std::printf("%s: %d scan periods, %d sightings\n", shown.c_str(), stats.periods,
                stats.accepted);
    sightings.insert(sightings.end(), some.begin(), some.end());
  }
  cal::FitSettings settings;
  settings.fitted = o.fit == "default" ? cal::default_fitted_set() : cal::all_parameters();
  settings.identified_part_only = o.fit != "default";
  settings.prior_sigma_scales = o.prior_sigma;
  settings.sighting_sigma_rad = zenith::ctl::deg_to_rad(o.sighting_sigma_deg);
  const cal::PointingModel start = cal::nominal_model(acu.control.geometry, acu.control.alignment);
  const cal::FitResult r = cal::fit(start, acu.control.geometry, sightings, settings);
  print_fit(r, o.fit == "default");
  cal::Calibration c{acu.control.geometry, r.model, {}};
  c.fit.sightings = static_cast<int>(sightings.size());
  c.fit.rms_before_deg = rad_to_deg(r.rms_before_rad);
  c.fit.rms_after_deg = rad_to_deg(r.rms_after_rad);
  c.fit.identified = static_cast<int>(r.fitted.size() - r.fitted_set.unidentified.size());
  for (const cal::Combination& u : r.fitted_set.unidentified)
    c.fit.unidentified.push_back(cal::describe(u));
  std::ofstream(o.out) << cal::format_calibration(c);
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-calibrate: the mount as built, from tracking runs (docs/calibration.md)"};
  app.require_subcommand(1);
  Options o;
  CLI::App* fit = app.add_subcommand("fit", "fit calibration.yaml from bench tracking runs");
  fit->add_option("paths", o.paths, "telemetry.csv files or folders with them")->required();
  fit->add_option("--acu", o.acu,
                  "the controller's acu.yaml (default: beside the first telemetry)");
  fit->add_option("--out", o.out, "the calibration written")->capture_default_str();
  fit->add_option("--report", o.report, "the fit's report to this file (default: stdout)");
  fit->add_option("--fit", o.fit,
                  "identified: the catalogue's identified part; default: the reduced set")
      ->check(CLI::IsMember({"identified", "default"}))
      ->capture_default_str();
  fit->add_option("--prior-sigma", o.prior_sigma,
                  "prior on each parameter, in typical sizes (0.1 mm, 1 mrad); 0: none")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  fit->add_option("--sighting-sigma-deg", o.sighting_sigma_deg,
                  "a sighting's noise, against which the prior is weighed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  fit->add_option("--skip-estimates", o.sightings.skip_estimates,
                  "scan estimates skipped at the start of each run (acquisition)")
      ->capture_default_str();
  fit->add_option("--max-elevation-deg", o.sightings.max_elevation_deg,
                  "periods above it are not used")
      ->capture_default_str();
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-calibrate")) {
    return *exit;
  }
  try {
    return run_fit(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "zenith-calibrate: %s\n", e.what());
    return 2;
  } catch (const zenith::config::ConfigError& e) {
    std::fprintf(stderr, "zenith-calibrate: %s\n", e.what());
    return 2;
  } catch (const zenith::calibrate::CsvError& e) {
    std::fprintf(stderr, "zenith-calibrate: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-calibrate: %s\n", e.what());
    return 1;
  }
}
