// write_report_figures on several processes writes the same files, byte for byte, as on one, and a
// figure that cannot be written fails the call whichever process drew it.
#include "experiment/figures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/files.h"

namespace fuselab {
namespace {

namespace fs = std::filesystem;

std::vector<ReportFigure> small_figures(int count) {
  std::vector<ReportFigure> out;
  for (int k = 0; k < count; ++k) {
    plot::Chart c;
    c.title = "figure " + std::to_string(k);
    c.x_label = "x";
    c.y_label = "y";
    plot::Line l;
    l.label = "line";
    l.x = {0.0, 0.5, 1.0};
    l.y = {0.1 * k, 0.9, 0.2};
    l.color = {200, 30, 30};
    c.lines.push_back(l);
    plot::Figure f;
    f.width_px = 320;
    f.height_px = 240;
    f.panels.push_back(c);
    out.push_back({"figure_" + std::to_string(k) + ".png", "title", "look", f});
  }
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("fuselab_figures_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ReportFigures, ThreeProcessesWriteTheSameBytesAsOne) {
  const std::vector<ReportFigure> figures = small_figures(5);
  const fs::path one = fresh_dir("one"), three = fresh_dir("three");
  write_report_figures(one.string(), figures, 1);
  write_report_figures(three.string(), figures, 3);
  for (const auto& f : figures) {
    ASSERT_TRUE(fs::exists(one / f.file)) << f.file;
    ASSERT_TRUE(fs::exists(three / f.file)) << f.file;
    const std::string a = read_file((one / f.file).string()), b = read_file((three / f.file).string());
    EXPECT_GT(a.size(), 1000u) << f.file;
    EXPECT_EQ(a, b) << f.file;
  }
  // and the figures differ from one another: the comparison above is not of one image five times
  EXPECT_NE(read_file((one / figures[0].file).string()), read_file((one / figures[1].file).string()));
}

TEST(ReportFigures, AFigureThatCannotBeWrittenFailsTheCallOnOneOrSeveralProcesses) {
  for (int jobs : {1, 2}) {
    std::vector<ReportFigure> figures = small_figures(4);
    figures[3].file = "no_such_folder/figure.png";
    const fs::path d = fresh_dir("fail" + std::to_string(jobs));
    EXPECT_ANY_THROW(write_report_figures(d.string(), figures, jobs)) << jobs << " jobs";
  }
}

}  // namespace
}  // namespace fuselab
