#include "experiment/demo_output.h"

#include "core/csv.h"
#include "core/files.h"
#include "core/provenance.h"
#include "render/image.h"
#include "sim/outcome_json.h"

namespace fuselab {

std::string trajectory_from_recording(const std::string& recording_csv, const std::string& name) {
  // trajectory from the recording's pose columns is the same data; written in the drive format too
  std::string traj = "t_s,x_m,y_m,yaw_rad,v_mps,omega_radps\n";
  const CsvTable t = parse_csv(recording_csv, name);
  const int c0 = t.column("t_s"), cx = t.column("x_m"), cy = t.column("y_m"), cyaw = t.column("yaw_rad"),
            cv = t.column("meas_v_mps"), cw = t.column("meas_omega_radps");
  for (const auto& row : t.rows)
    traj += row[c0] + "," + row[cx] + "," + row[cy] + "," + row[cyaw] + "," + row[cv] + "," + row[cw] + "\n";
  return traj;
}

nlohmann::json demonstration_outcome_json(const LoadedExperiment& x, const DemoResult& r) {
  nlohmann::json outcome = to_json(r.outcome);
  outcome["arrived"] = r.arrived;
  outcome["provenance"] = provenance(x.files, r.seed);
  for (const auto& l : r.learned) outcome["learned"][method_name(l.method)] = learn_json(l);
  return outcome;
}

void write_demonstration(const std::string& dir, const LoadedExperiment& x, const DemoResult& r, const nlohmann::json& outcome) {
  const auto prov = provenance(x.files, r.seed);
  write_file_atomic(dir + "/recording.csv", r.recording_csv);
  write_json(dir + "/recording.json", {{"provenance", prov}, {"behaviors", x.experiment.behaviors}});
  write_file_atomic(dir + "/joystick.csv", r.joystick_csv);
  write_file_atomic(dir + "/perception.csv", r.perception_csv);
  write_file_atomic(dir + "/perception.json", r.perception_json);
  write_json(dir + "/joystick.json", {{"provenance", prov}});
  write_file_atomic(dir + "/trajectory.csv", trajectory_from_recording(r.recording_csv, dir + "/recording.csv"));
  write_json(dir + "/outcome.json", outcome);
  if (!r.snapshot.rgb.empty()) write_png(dir + "/snapshot.png", r.snapshot);
}

}  // namespace fuselab
