// fuselab.world: the generated worlds of `fuselab world` (README), parsed as load_world parses a file.
#include <pybind11/stl.h>

#include "core/files.h"
#include "python/bindings.h"
#include "world/generators.h"
#include "world/sdf_loader.h"

namespace py = pybind11;

namespace fuselab::python {
namespace {

/// The generated SDF as a World: written to `out` and loaded from there when given (the file then names
/// it everywhere), else parsed from the text under the name `<generated NAME>`.
std::shared_ptr<PyWorld> generated(const std::string& sdf, const std::string& kind, const std::optional<std::string>& out) {
  auto w = std::make_shared<PyWorld>();
  if (out) {
    write_file_atomic(*out, sdf);
    w->desc = load_sdf_world(*out);
    w->path = *out;
  } else {
    w->path = "<generated " + kind + ">";
    w->desc = parse_sdf_world(sdf, w->path);
  }
  w->sdf = sdf;
  return w;
}

}  // namespace

void bind_world(py::module_& m) {
  py::module_ w = m.def_submodule("world", "the generated worlds of `fuselab world` (README)");
  w.def("corridors", [](const std::vector<double>& widths, double length_m, double spacing_m, const std::string& name,
                        const std::optional<std::string>& out) {
    CorridorsOptions o;
    o.widths_m = widths;
    o.length_m = length_m;
    o.spacing_m = spacing_m;
    o.world_name = name;
    return generated(generate_corridors(o), "corridors", out);
  }, py::arg("widths") = std::vector<double>{0.7, 1.2, 2.0}, py::arg("length_m") = 5.0, py::arg("spacing_m") = 3.0,
     py::arg("name") = "corridors", py::arg("out") = py::none(),
     "parallel corridors along +x of these clear widths (m), south to north, as `fuselab world corridors` (scenario 1)");
  w.def("gap", [](double gap_width_m, double gap_length_m, double bypass_width_m, const std::string& name,
                  const std::optional<std::string>& out) {
    GapOptions o;
    o.gap_width_m = gap_width_m;
    o.gap_length_m = gap_length_m;
    o.bypass_width_m = bypass_width_m;
    o.world_name = name;
    return generated(generate_gap(o), "gap", out);
  }, py::arg("gap_width_m") = 1.0, py::arg("gap_length_m") = 4.0, py::arg("bypass_width_m") = 3.0, py::arg("name") = "gap",
     py::arg("out") = py::none(), "a goal behind a narrow corridor through a block, with a way around (scenario 2)");
  w.def("fork", [](double narrow_width_m, double narrow_length_m, double approach_width_m, const std::string& name,
                   const std::optional<std::string>& out) {
    ForkOptions o;
    o.narrow_width_m = narrow_width_m;
    o.narrow_length_m = narrow_length_m;
    o.approach_width_m = approach_width_m;
    o.world_name = name;
    return generated(generate_fork(o), "fork", out);
  }, py::arg("narrow_width_m") = 1.0, py::arg("narrow_length_m") = 3.0, py::arg("approach_width_m") = 2.0,
     py::arg("name") = "fork", py::arg("out") = py::none(),
     "a narrow direct corridor to the goal and a wide detour out of its sight (scenario 3)");
  w.def("arena", [](double size_m, int obstacles, std::uint64_t seed, const std::string& name, const std::optional<std::string>& out) {
    ArenaOptions o;
    o.size_m = size_m;
    o.obstacles = obstacles;
    o.seed = seed;
    o.world_name = name;
    return generated(generate_arena(o), "arena", out);
  }, py::arg("size_m") = 20.0, py::arg("obstacles") = 100, py::arg("seed") = 1, py::arg("name") = "arena",
     py::arg("out") = py::none(), "a walled square with random boxes and cylinders (benchmarks)");
}

}  // namespace fuselab::python
