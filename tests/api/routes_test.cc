#include <gtest/gtest.h>

#include <sstream>

#include "route_runs.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/contact.h"
#include "srblab/engine/equilibrium.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RunRoute;

TEST(FrequenciesRoute, EqualsTheEngineForThePapersCase) {
  const json r = RunRoute("frequencies", json::object());
  const auto f = engine::CalcCharacteristicFrequencies(
      engine::Bearing22216EK(), {.inner = units::RpmToRadS(750), .outer = 0});
  EXPECT_DOUBLE_EQ(r["bpfo_hz"].get<double>(), f.bpfo_hz);
  EXPECT_DOUBLE_EQ(r["bpfi_hz"].get<double>(), f.bpfi_hz);
  EXPECT_NEAR(r["bpfo_hz"].get<double>(), 115.95, 0.01);
  EXPECT_NEAR(r["shaft_hz"].get<double>(), 12.5, 1e-12);
}

TEST(FrequenciesRoute, ScalesLinearlyWithSpeed) {
  const double a = RunRoute("frequencies", {{"speed_rpm", 600}})["bpfi_hz"].get<double>();
  const double b = RunRoute("frequencies", {{"speed_rpm", 1200}})["bpfi_hz"].get<double>();
  EXPECT_NEAR(b, 2 * a, 1e-12 * b);
}

TEST(StiffnessRoute, ReportsBothContactsAndTheSeriesTotal) {
  const json r = RunRoute("stiffness", {{"contact_model", "exact"}});
  const auto s =
      engine::CalcContactStiffness(engine::Bearing22216EK(), engine::ContactModel::kExact);
  EXPECT_DOUBLE_EQ(r["total_N_per_m1_5"].get<double>(), s.total);
  EXPECT_DOUBLE_EQ(r["inner"]["ellipticity"].get<double>(), s.inner.ellipticity);
  EXPECT_NEAR(r["outer"]["radius_x_mm"].get<double>(), s.outer.radius_x * 1e3, 1e-12);
}

TEST(EquilibriumRoute, DisplacementBalancesTheLoadAndOffersPlotAndCsv) {
  const json body = {{"load_N", {{"x", 0}, {"y", -10000}, {"z", 0}}}};
  const json r = RunRoute("equilibrium", body);
  EXPECT_EQ(r["status"], "converged");
  const engine::BearingForceModel model({});
  const Eigen::Vector3d e(r["displacement_um"]["x"].get<double>() * 1e-6,
                          r["displacement_um"]["y"].get<double>() * 1e-6,
                          r["displacement_um"]["z"].get<double>() * 1e-6);
  const Eigen::Vector3d f = model.CalcForce(e, {});
  // JSON doubles round-trip exactly; the residual is the solver's (1e-10 relative).
  EXPECT_NEAR(f.y(), 10000, 1e-6);
  ASSERT_EQ(PlotNames("equilibrium", r), std::vector<std::string>{"roller_loads"});
  const std::string csv = BuildCsv("equilibrium", r, "rollers");
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header,
            "row,index,angle_deg,deflection_um,load_N,contact_angle_deg,outer_load_N,"
            "outer_contact_angle_deg");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, 42);
  EXPECT_THROW(BuildCsv("equilibrium", r, "nope"), ApiError);
}

TEST(EquilibriumRoute, ZeroLoadIsAModelRefusal) {
  try {
    RunRoute("equilibrium", {{"load_N", {{"y", 0}}}});
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.code(), "zero_load");
    EXPECT_EQ(e.field(), "load_N");
  }
}

}  // namespace
}  // namespace srblab::api
