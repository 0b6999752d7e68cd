// [[motions]] in a case file (io/case_motions.cpp) and releases in a moving
// frame ([initial] frame): the lift-off law and the CSV table reach the model
// in SI, a body shed from a moving vehicle starts with the vehicle's pose and
// motion at its release time, and bad motions are refused at their line.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/case_reader.hpp"
#include "kernel/euler.hpp"
#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace dtraj::test {
namespace {

const std::string kSphere = std::string(DTRAJ_SOURCE_DIR) + "/examples/default/sphere.aero";

std::string Base(const std::string& units = "SI") {
  return "units = \"" + units + "\"\n[debris]\naero = \"" + kSphere +
         "\"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]\n[end]\nt_max = 30.0\n";
}

const std::string kVehicle =
    "[[motions]]\nname = \"vehicle\"\nposition = [0.0, 0.0, 14.0]\neuler_deg = [30.0, 0.0, 0.0]\n"
    "liftoff = { release_time = 1.0, acceleration = 11.8, drift = [0.5, 0.0, 0.0], roll_rate_deg = 6.0 }\n";

double Dist(const Vec3d& a, const Vec3d& b) { return Norm(a - b); }

TEST_CASE("motions: a lift-off law and a CSV table reach the model in SI") {
  TempDir tmp("dtraj-motions");
  tmp.Write("motion.csv", "t,x,y,z,psi,theta,phi\n0,0,0,10,0,0,0\n2,0,0,12,0,0,90\n4,0,0,18,0,0,180\n");
  const Case c = ParseCase(Base() + kVehicle +
                               "[[motions]]\nname = \"crane\"\ntable = \"motion.csv\"\n"
                               "[initial]\nposition = [0.0, 50.0, 30.0]\n",
                           tmp / "case.toml");
  REQUIRE(c.motions.size() == 2);
  const FramePose v = c.motions[0].At(3.0);  // 2 s after the release
  CHECK(Dist(v.p_W, Vec3d{0, 0, 14} + 2.0 * Vec3d{0.5, 0, 11.8}) < 1e-12);
  CHECK(Dist(v.v_W, Vec3d{1.0, 0, 23.6}) < 1e-12);
  CHECK(AttitudeError(v.q_WF, QuatFromEuler321({30 * kDegToRad, 0, 0}) * AxisAngle({0, 0, 1}, 12 * kDegToRad)) < 1e-12);
  const FramePose m = c.motions[1].At(2.0);
  CHECK(Dist(m.p_W, {0, 0, 12}) < 1e-14);
  CHECK(AttitudeError(m.q_WF, QuatFromEuler321({0, 0, kPi / 2})) < 1e-14);
  CHECK(c.inputs.back().find("motion.csv") != std::string::npos);  // the shards' digest reads it

  // US units: lengths in ft, accelerations in ft/s^2
  const Case us = ParseCase(Base("US") + kVehicle + "[initial]\nposition = [0.0, 50.0, 30.0]\n", tmp / "us.toml");
  CHECK(Dist(us.motions[0].At(1.0).p_W, {0, 0, 14 * 0.3048}) < 1e-12);
  CHECK(Dist(us.motions[0].At(2.0).v_W, Vec3d{0.5, 0, 11.8} * 0.3048) < 1e-12);
}

TEST_CASE("motions: a body released from the moving vehicle starts with its pose and motion") {
  TempDir tmp("dtraj-motions");
  // ice on the skin: 3.7 m out along the frame's x, 20 m up its axis, pushed off at 1 m/s, 3 s after T0
  const Case c = ParseCase(Base() + kVehicle +
                               "[initial]\nframe = \"vehicle\"\ntime = 4.0\nposition = [3.7, 0.0, 20.0]\n"
                               "velocity = [1.0, 0.0, 0.0]\neuler_deg = [0.0, 10.0, 0.0]\nbody_rates_deg = [0.0, 5.0, 0.0]\n",
                           tmp / "case.toml");
  const FramePose f = c.motions[0].At(4.0);
  const BodyInit init = CaseSampleSource(c).Make(0);
  const Vec3d r_F{3.7, 0, 20};
  const Mat3d R = ToMatrix(f.q_WF);
  CHECK(init.t0_s == 4.0);
  CHECK(Dist(init.x0.p_W(), f.p_W + Rotate(R, r_F)) < 1e-12);
  CHECK(Dist(init.x0.v_W(), f.v_W + Cross(f.w_W, Rotate(R, r_F)) + Rotate(R, Vec3d{1, 0, 0})) < 1e-12);
  CHECK(AttitudeError(init.x0.q_WB(), f.q_WF * QuatFromEuler321({0, 10 * kDegToRad, 0})) < 1e-12);
  // body rates relative to the frame, plus the frame's own rotation
  CHECK(Dist(init.x0.w_B(), kDegToRad * Vec3d{0, 5, 0} + RotateInv(ToMatrix(init.x0.q_WB()), f.w_W)) < 1e-14);
  CHECK(Norm(f.w_W) > 0.1);  // the roll is there to be accounted for

  // zero Euler offsets of a dispersion compose with the same frame: the release's attitude, bit for bit
  const Case mc = ParseCase(Base() + kVehicle +
                                "[initial]\nframe = \"vehicle\"\ntime = 4.0\nposition = [3.7, 0.0, 20.0]\n"
                                "euler_deg = [0.0, 10.0, 0.0]\n[monte_carlo]\nsamples = 3\nseed = 1\n"
                                "[dispersions]\nattitude = { theta = { dist = \"fixed\", value = 0.0 } }\n",
                            tmp / "mc.toml");
  const Quatd q = CaseSampleSource(mc).Make(2).x0.q_WB();
  const Quatd q_rel = mc.releases[0].init.x0.q_WB();
  CHECK((q.w == q_rel.w && q.x == q_rel.x && q.y == q_rel.y && q.z == q_rel.z));
}

TEST_CASE("motions: a field's motion keys are refused at their line when they make no sense") {
  TempDir tmp("dtraj-motions");
  const std::string pad = std::string(DTRAJ_SOURCE_DIR) + "/examples/pad/";
  const std::string field = "[field]\nformat = \"plot3d\"\ngrid = \"" + pad + "flow.xyz\"\nsolutions = [\"" + pad +
                            "flow.q\"]\n[field.reference]\npressure = 101325.0\ntemperature = 288.15\n";
  const std::string init = "[initial]\nposition = [0.0, 0.0, 30.0]\n";
  auto error = [&](const std::string& keys) {
    const std::string f = field;
    const std::size_t at = f.find("[field.reference]");
    return ErrorOf([&] { ParseCase(Base() + kVehicle + init + f.substr(0, at) + keys + f.substr(at), tmp / "c.toml"); });
  };
  CHECK(Has(error("motion = \"rocket\"\n"), "field.motion: no motion named \"rocket\""));
  CHECK(Has(error("motion_blocks = [2]\n"), "field.motion_blocks: give field.motion too"));
  CHECK(Has(error("motion = \"vehicle\"\nmotion_blocks = [0]\n"), "field.motion_blocks: expected block numbers >= 1, got 0"));
  CHECK(Has(error("motion = \"vehicle\"\nmotion_blocks = [1.5]\n"), "expected block numbers >= 1, got 1.5"));
  CHECK(Has(error("motion = \"vehicle\"\nmotion_blocks = [3]\n"), "field.motion_blocks: block 3 of 2"));
  CHECK(Has(error("motion = \"vehicle\"\nvelocity_frame = \"body\"\n"), "field.velocity_frame"));
  // a grid surface moves with its field, never by a motion of its own
  CHECK(Has(ErrorOf([&] {
              ParseCase(Base() + kVehicle + init + field +
                            "[[surfaces]]\ngrid_wall = { block = 1, axis = \"k\", index = 0 }\nmotion = \"vehicle\"\n",
                        tmp / "c.toml");
            }),
            "surfaces[1].motion: only a mesh surface takes a motion"));
  // a release CSV's frame column names a motion or "world"
  tmp.Write("rel.csv", "id,frame,x,y,z\na,vehicle,3.7,0,20\nb,world,0,0,30\nc,rocket,0,0,30\n");
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + kVehicle + "[initial]\nreleases = \"rel.csv\"\n", tmp / "c.toml"); }),
            "rel.csv:4: column 'frame': no motion named 'rocket'"));
}

TEST_CASE("motions: a release from the vehicle with a dispersed release time leaves the vehicle where it is then") {
  // ice on the skin released between 1 and 4 s: each sample starts on the
  // vehicle as it is at its own release time, its position dispersed along
  // the frame's axis (the station), its push-off in the frame's axes
  TempDir tmp("dtraj-motions");
  const Case c = ParseCase(Base() + kVehicle +
                               "[initial]\nframe = \"vehicle\"\nposition = [3.7, 0.0, 20.0]\nvelocity = [1.0, 0.0, 0.0]\n"
                               "[monte_carlo]\nsamples = 40\nseed = 3\n"
                               "[dispersions]\nrelease_time = { dist = \"uniform\", min = 1.0, max = 4.0 }\n"
                               "position = { z = { dist = \"uniform\", min = -2.0, max = 2.0 } }\n",
                           tmp / "case.toml");
  const CaseSampleSource src(c);
  double worst = 0, spread = 0;
  for (std::size_t k = 0; k < 40; ++k) {
    const BodyInit init = src.Make(k);
    const FramePose f = c.motions[0].At(init.t0_s);
    const Vec3d r_F = f.PointF(init.x0.p_W());
    worst = std::max({worst, std::abs(r_F.x - 3.7), std::abs(r_F.y)});
    CHECK(std::abs(r_F.z - 20.0) <= 2.0 + 1e-9);
    spread = std::max(spread, std::abs(r_F.z - 20.0));
    // it leaves at the push-off relative to the vehicle's point
    CHECK(Dist(init.x0.v_W() - f.PointVelocityW(init.x0.p_W()), f.VectorW({1, 0, 0})) < 1e-9);
  }
  CHECK(worst < 1e-9);
  CHECK(spread > 1.0);
}

TEST_CASE("motions: bad motions and frames are refused at their line") {
  TempDir tmp("dtraj-motions");
  const std::string init = "[initial]\nposition = [0.0, 0.0, 30.0]\n";
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + "[[motions]]\nname = \"m\"\n" + init, tmp / "c.toml"); }),
            "[motions[1]]: expected exactly one of liftoff (a law) or table (a CSV file)"));
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + kVehicle + kVehicle + init, tmp / "c.toml"); }),
            "motion name \"vehicle\" is used twice"));
  CHECK(Has(ErrorOf([&] {
              ParseCase(Base() + "[[motions]]\nname = \"m\"\nliftoff = { direction = [0, 0, 0], acceleration = 1 }\n" +
                            init,
                        tmp / "c.toml");
            }),
            "motions[1].liftoff.direction: expected a nonzero, finite direction"));
  CHECK(Has(ErrorOf([&] {
              ParseCase(Base() + kVehicle + "[initial]\nframe = \"rocket\"\nposition = [0.0, 0.0, 30.0]\n", tmp / "c.toml");
            }),
            "initial.frame: no motion named \"rocket\""));
  tmp.Write("back.csv", "t,x,y,z\n0,0,0,0\n2,0,0,1\n1,0,0,2\n");
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + "[[motions]]\nname = \"m\"\ntable = \"back.csv\"\n" + init, tmp / "c.toml"); }),
            "back.csv:4: column 't': times must increase (1 is not after 2)"));
  tmp.Write("half.csv", "t,x,y,z,vx\n0,0,0,0,1\n");
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + "[[motions]]\nname = \"m\"\ntable = \"half.csv\"\n" + init, tmp / "c.toml"); }),
            "half.csv:1: give all of the columns vx, vy, vz or none"));
  tmp.Write("zero.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,0,0,0,0\n");
  CHECK(Has(ErrorOf([&] { ParseCase(Base() + "[[motions]]\nname = \"m\"\ntable = \"zero.csv\"\n" + init, tmp / "c.toml"); }),
            "zero.csv:2: the attitude quaternion is zero"));
}

TEST_CASE("motions: a surface that names a motion moves with it, its mesh placed in the motion's frame") {
  TempDir tmp("dtraj-motions");
  // a 2 m plate, placed 5 m up the vehicle frame's axis and moving with it
  tmp.Write("plate.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n");
  const std::string init = "[initial]\nposition = [0.0, 0.0, 30.0]\n";
  const Case c = ParseCase(Base() + kVehicle + init +
                               "[[surfaces]]\nname = \"deck\"\nmesh = \"plate.obj\"\nscale = 10.0\n"
                               "[[surfaces]]\nname = \"skin\"\nmesh = \"plate.obj\"\ntranslate = [0.0, 0.0, 5.0]\n"
                               "motion = \"vehicle\"\n",
                           tmp / "case.toml");
  REQUIRE(c.facility);
  CHECK(c.facility->Moving());
  CHECK_FALSE(c.facility->SurfaceMoves(0));
  REQUIRE(c.facility->SurfaceMoves(1));
  CHECK(c.surface_specs[1].motion == 0);
  // 2 s after the release the frame is 23.6 m up from 14 m (plus drift); the plate 5 m above its origin
  const FramePose P = c.facility->SurfaceFrame(1, 3.0);
  CHECK(Dist(P.p_W, c.motions[0].At(3.0).p_W) < 1e-15);
  const Vec3d plate_W = P.PointW({0, 0, 5});
  SurfaceHit hit;
  REQUIRE(c.facility->FirstHit(plate_W + Vec3d{0, 0, 0.5}, 3.0, plate_W - Vec3d{0, 0, 0.5}, 3.0, &hit));
  CHECK(hit.surface == 1);
  CHECK(Dist(hit.p_S, {0, 0, 5}) < 1e-9);
  // at time 0 the plate is still at 14 + 5 m: a segment there at t = 3 s misses it
  CHECK_FALSE(c.facility->FirstHit({0, 0, 19.5}, 3.0, {0, 0, 18.5}, 3.0, &hit));
  REQUIRE(c.facility->FirstHit({0, 0, 19.5}, 0.0, {0, 0, 18.5}, 0.0, &hit));
  CHECK(hit.surface == 1);

  CHECK(Has(ErrorOf([&] {
              ParseCase(Base() + kVehicle + init + "[[surfaces]]\nmesh = \"plate.obj\"\nmotion = \"rocket\"\n",
                        tmp / "c.toml");
            }),
            "surfaces[1].motion: no motion named \"rocket\""));
}

}  // namespace
}  // namespace dtraj::test
