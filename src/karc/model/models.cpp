// The built-in robot models (docs/formats.md, "Models") and dynobench's, by their db-CBS
// names: the registry; each family's dynamics in its own file (builtin_models.hpp).
#include "karc/model/builtin_models.hpp"

#include <map>

namespace karc {

ModelPtr makeModel(const std::string &name) {
  static const std::map<std::string, ModelPtr> models = [] {
    std::map<std::string, ModelPtr> m;
    // dynobench's unicycles are 0.5 x 0.25 m boxes turned with the heading; karc's own
    // unicycle1 / unicycle2 keep the 0.28 m disc of the paper's scenarios.
    const Footprint box = Footprint::box(0.25, 0.125, 2);
    m["unicycle1"] = builtin::unicycle1("unicycle1", 0.5, Footprint::disc(0.28));
    auto u1box = builtin::unicycle1("unicycle_first_order_0", 0.5, box);
    for (const char *n : {"unicycle_first_order_0", "unicycle1_v0", "unicycle_first_order"})
      m[n] = u1box;
    m["unicycle_first_order_0_sphere"] = builtin::unicycle1("unicycle_first_order_0_sphere", 2.0, Footprint::disc(0.4));
    m["unicycle2"] = builtin::unicycle2("unicycle2", Footprint::disc(0.28));
    auto u2box = builtin::unicycle2("unicycle_second_order_0", box);
    for (const char *n : {"unicycle_second_order_0", "unicycle2_v0"})
      m[n] = u2box;
    auto di = builtin::doubleIntegrator();
    for (const char *n : {"double_integrator", "double_integrator_0", "integrator2_2d_v0"})
      m[n] = di;
    auto si = builtin::integrator1();
    for (const char *n : {"integrator1_2d_v0", "single_integrator", "single_integrator_0"})
      m[n] = si;
    m["integrator2_3d_v0"] = builtin::integrator2_3d();
    m["car_first_order_with_1_trailers_0"] = builtin::carTrailer();
    m["quadrotor"] = builtin::quadrotor();
    return m;
  }();
  auto it = models.find(name);
  return it == models.end() ? nullptr : it->second;
}

std::vector<std::string> modelNames() {
  return {"unicycle1",         "unicycle_first_order_0",  "unicycle_first_order_0_sphere",
          "unicycle2",         "unicycle_second_order_0", "double_integrator",
          "integrator1_2d_v0", "integrator2_3d_v0",       "car_first_order_with_1_trailers_0",
          "quadrotor"};
}

} // namespace karc
