#pragma once
/// \file report.md's figures (docs/formats.md "Figures"), built from a run's typed results (the
/// summaries of its units, the calibration's thresholds, the validation worlds' outlines) and drawn by
/// the plot module as PNGs beside report.md.
#include <map>
#include <string>
#include <vector>

#include "experiment/report.h"
#include "plot/plot.h"

namespace fuselab {

/// Every figure's size and PLplot character height (legible at the width report.md shows it).
inline constexpr int kFigureWidth_px = 1200;
inline constexpr int kFigureHeight_px = 800;
inline constexpr double kFigureCharHeight_px = 18.0;

/// A figure of the report: its file (relative to the output folder), what it shows (the image's alt
/// text) and the one line saying what to look at.
struct ReportFigure {
  std::string file;
  std::string title;
  std::string look_at;
  plot::Figure figure;
};

/// The report's figures for these experiments, in the report's order: the learned weights per
/// demonstration with `paper` (demonstration → the paper's Table 1 values; empty for `run`), the
/// weights against the passages' widths with the calibration's thresholds, every method's
/// validation matrix per experiment, and per experiment the default method's validation paths over
/// the validation world's outline. A figure whose data the run lacks (no two-behavior experiment, no
/// widths, no paths) is left out.
std::vector<ReportFigure> report_figures(const std::vector<ExperimentSummary>& sums,
                                         const std::map<std::string, std::vector<double>>& paper);

/// Writes each figure into `dir` (plot::write_png: whole, through write_file_atomic), on `jobs`
/// processes (parallel/worker_pool.h): each figure is drawn by one of them, the same bytes whichever.
void write_report_figures(const std::string& dir, const std::vector<ReportFigure>& figures, int jobs = 1);

/// The outline of a world in the xy plane: one polygon per box or cylinder collision of every model
/// but the ground (cylinders as 24-gons). Empty when the file cannot be loaded (a merged folder on
/// another machine: the paths are drawn without it).
std::vector<plot::Polygon> world_outline(const std::string& world_path);
/// The same of a loaded world.
std::vector<plot::Polygon> world_outline(const WorldDesc& world);

}  // namespace fuselab
