#pragma once
/// \file `fuselab teach --compare DIR` (docs/teach.md, "Comparing teachers"): every try under DIR
/// side by side: each method's weights and how its controller does at the experiment's validation
/// starts, as teachers.csv and teachers.png.
#include <string>
#include <vector>

namespace fuselab::web {

/// One row of teachers.csv.
struct TeacherRow {
  std::string teacher, demo;
  int try_number = 0;
  std::string method, behavior;
  double weight = 0.0;  ///< NaN: no estimate (an empty cell)
  int validation_successes = 0, validation_runs = 0;
  bool at_bound = false;  ///< the weight reached the search bound (the try's learned "at_bound")
};

/// The rows of every try DIR/<teacher>/<demo>-<n>/outcome.json: teachers, demonstrations and tries
/// in order (tries by number), then the experiment's methods in its order, then its behaviors. Each
/// method's weights run every validation start of the try's experiment (its provenance's first input,
/// resolved as `fuselab run` resolves files) with the seeds `fuselab run` gives that unit. Throws
/// InputError naming the file for a try whose outcome.json is not a teach try's, RunError when DIR holds none.
std::vector<TeacherRow> compare_tries(const std::string& dir);

/// teachers.csv text: `teacher,demo,try,method,behavior,weight,validation_successes,validation_runs,at_bound`.
std::string teachers_csv(const std::vector<TeacherRow>& rows);

/// Writes DIR/teachers.csv and, when some weight can be drawn, DIR/teachers.png (PLplot: one panel
/// per demonstration, each method's learned weight of the second behavior per try, log y). Returns 0.
int run_compare(const std::string& dir);

}  // namespace fuselab::web
