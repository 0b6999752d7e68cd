// BuildModel (model/scenario.hpp): a Scenario validated and resolved into
// the built model. The case reader refuses what it can at the key, quoting
// the file's text; every rule is checked here again on the SI values, so
// that a scenario built in code is held to the same rules, and the rules
// that join several fields (inertia, dt_min <= dt_max, releases inside the
// end conditions, ...) are checked only here, with the file's location from
// Scenario::origins.
#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/statistics.hpp"
#include "model/aero_check.hpp"
#include "model/checks.hpp"
#include "model/inertia.hpp"
#include "model/scenario.hpp"

namespace dtraj {

BodyState<double> StateInFrame(const FramePose& P, const Vec3d& p_F, const Vec3d& v_F, const Vec3d& euler_deg,
                               const Vec3d& w_rel_B) {
  BodyState<double> x;
  const Vec3d p_W = P.PointW(p_F);
  x.set_p_W(p_W);
  x.set_v_W(P.PointVelocityW(p_W) + P.VectorW(v_F));
  x.set_q_WB(AttitudeFrom(P.q_WF, euler_deg));
  // rates relative to inertial space: the relative ones plus the frame's rotation, in body axes
  x.set_w_B(w_rel_B + RotateInv(ToMatrix(x.q_WB()), P.w_W));
  return x;
}


namespace {

std::string Indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i + 1) + "]"; }

class Builder {
 public:
  explicit Builder(const Scenario& s) : s_(s), u_(UnitsOf(s.units)) {}

  Case Build() {
    c_.path = s_.path;
    c_.name = s_.name;
    c_.units = s_.units;
    if (!IsSafeName(c_.name)) Fail("name", "invalid case name \"" + c_.name + "\": " + kSafeNameRule);
    BuildEnvironment();
    BuildIntegrator();
    BuildEnd();
    BuildTables();
    BuildDebris();
    BuildReleases();
    BuildEnsemble();
    BuildOutput();
    BuildStatistics();
    BuildTargets();
    BuildAutoProposal();
    c_.warnings = s_.warnings;
    c_.motions = s_.motions;
    c_.text = s_.text;
    c_.inputs = s_.inputs;
    return std::move(c_);
  }

 private:
  // InputError at where the field came from (Scenario::origins), else naming the field.
  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    if (const auto it = s_.origins.find(field); it != s_.origins.end()) {
      throw InputError(it->second.loc, it->second.key.empty() ? message : it->second.key + ": " + message);
    }
    throw InputError(FileLoc{field, 0}, message);
  }
  // The same for a field of release k: without an origin of its own, the release's `where`.
  [[noreturn]] void FailRelease(std::size_t k, const std::string& field, const std::string& message) const {
    const std::string name = field.empty() ? Indexed("releases", k) : Indexed("releases", k) + "." + field;
    const FileLoc& where = s_.releases[k].where;
    if (s_.origins.count(name) == 0 && !where.file.empty()) throw InputError(where, message);
    Fail(name, message);
  }
  void Positive(const std::string& field, double v) const {
    if (!(v > 0.0)) Fail(field, "expected a number > 0, got " + ShortestNum(v));
  }
  void NonNegative(const std::string& field, double v) const {
    if (!(v >= 0.0)) Fail(field, "expected a number >= 0, got " + ShortestNum(v));
  }
  void OffOrAtLeastOne(const std::string& field, double v) const {
    if (!(v == 0.0 || v >= 1.0)) Fail(field, "expected 0 (off) or a number >= 1, got " + ShortestNum(v));
  }

  void BuildEnvironment() {
    Environment& env = c_.model.env;
    env = s_.env;
    if (env.earth.on) Fail("env.earth", "set Scenario::earth (an EarthSpec) instead; BuildModel makes the Earth model");
    if (env.field || env.surfaces) Fail("env.field", "set Scenario::field and Scenario::facility instead (they own what the model points to)");
    if (s_.earth && s_.earth->shape != EarthShape::kFlat) {
      try {
        env.earth = MakeEarthModel(*s_.earth);
      } catch (const std::invalid_argument& e) {
        Fail("earth", e.what());
      }
    }
    if (env.atmosphere == AtmosphereKind::kUniform) {
      Positive("env.uniform.rho_kgpm3", env.uniform.rho_kgpm3);
      Positive("env.uniform.p_Pa", env.uniform.p_Pa);
      Positive("env.uniform.T_K", env.uniform.T_K);
      Positive("env.uniform.a_mps", env.uniform.a_mps);
      Positive("env.uniform.mu_Pas", env.uniform.mu_Pas);
    }
    if (env.gravity.kind == GravityKind::kInverseSquare && !(Norm(env.gravity.g_W) > 0.0))
      Fail("env.gravity.g_W", "inverse_square gravity needs a nonzero vector");
    const WindModel& w = env.wind;
    if (w.frame == WindFrame::kNed && !env.earth.on)
      Fail("env.wind.frame", "\"ned\" winds need the Earth model (Scenario::earth)");
    if (w.kind == WindKind::kTable) {
      const std::size_t n = w.table_h_m.size();
      if (n < 2) Fail("env.wind.table_h_m", "a wind table needs at least 2 altitudes, got " + std::to_string(n));
      for (std::size_t i = 1; i < n; ++i) {
        if (!(w.table_h_m[i] > w.table_h_m[i - 1])) Fail("env.wind.table_h_m", "altitudes must be strictly increasing");
      }
      if (w.table_vx_W.size() != n || w.table_vy_W.size() != n || w.table_vz_W.size() != n)
        Fail("env.wind.table_vx_W", "expected one wind vector per altitude");
    }
    PrepareWind(env.wind);  // the power law's table
    env.field = s_.field.get();
    if (!s_.surface_specs.empty() && !s_.facility)
      Fail("facility", "surface_specs are given but no facility (build it from them, io/facility_loader.hpp)");
    c_.surface_specs = s_.surface_specs;
    c_.facility = s_.facility;
    c_.field = s_.field;
    c_.field_spec = s_.field_spec;
    env.surfaces = c_.facility.get();

    AeroSettings& a = c_.model.dynamics.aero;
    a = s_.aero;
    NonNegative("aero.v_min_damping_mps", a.v_min_damping_mps);
    NonNegative("aero.v_zero_mps", a.v_zero_mps);
  }

  void BuildIntegrator() {
    const IntegratorSpec& in = s_.integrator;
    IntegratorSettings& out = c_.model.integrator;
    c_.model.dynamics.dof = in.dof;
    out.method = in.method;
    Positive("integrator.dt", in.dt_s);
    Positive("integrator.dt_min", in.dt_min_s);
    Positive("integrator.dt_max", in.dt_max_s);
    if (!(in.dt_min_s <= in.dt_max_s)) {
      Fail("integrator.dt_min",
           "expected dt_min <= dt_max, got dt_min = " + ShortestNum(in.dt_min_s) + " and dt_max = " + ShortestNum(in.dt_max_s));
    }
    if (!(in.safety > 0.0 && in.safety <= 1.0)) Fail("integrator.safety", "expected a number in (0, 1], got " + ShortestNum(in.safety));
    if (!(in.min_factor > 0.0 && in.min_factor <= 1.0))
      Fail("integrator.min_factor", "expected a number in (0, 1], got " + ShortestNum(in.min_factor));
    if (!(in.max_factor >= 1.0)) Fail("integrator.max_factor", "expected a number >= 1, got " + ShortestNum(in.max_factor));
    OffOrAtLeastOne("integrator.steps_per_cell", in.steps_per_cell);
    OffOrAtLeastOne("integrator.wall_steps", in.wall_steps);
    out.dt_s = in.dt_s;
    out.dt_min_s = in.dt_min_s;
    out.dt_max_s = in.dt_max_s;
    out.safety = in.safety;
    out.min_factor = in.min_factor;
    out.max_factor = in.max_factor;
    out.steps_per_cell = in.steps_per_cell;
    out.wall_steps = in.wall_steps;
    // tolerances per group of the 13 state components; a zero absolute one
    // would let a step pass with no error allowed where the state is zero
    Tolerances(in.abs_tol, "integrator.abs_tol", false, out.tol.abs);
    Tolerances(in.rel_tol, "integrator.rel_tol", true, out.tol.rel);
  }

  void Tolerances(const ToleranceGroups& g, const std::string& field, bool zero_ok, double* out) const {
    using S = BodyState<double>;
    const struct {
      const char* name;
      double v;
      int first, count;
    } groups[] = {{"position", g.position, S::kPos, 3},
                  {"velocity", g.velocity, S::kVel, 3},
                  {"attitude", g.attitude, S::kQuat, 4},
                  {"rate", g.rate, S::kRate, 3}};
    for (const auto& grp : groups) {
      const std::string f = field + "." + grp.name;
      if (zero_ok) {
        NonNegative(f, grp.v);
      } else {
        Positive(f, grp.v);
      }
      std::fill(out + grp.first, out + grp.first + grp.count, grp.v);
    }
  }

  void BuildEnd() {
    EndConditions& e = c_.model.end;
    e = s_.end;
    Positive("end.t_max", e.t_max_s);
    Positive("end.event_tolerance", e.event_tolerance_m);
    if (!(e.max_steps >= 1.0) || std::floor(e.max_steps) != e.max_steps)
      Fail("end.max_steps", "expected a whole number >= 1, got " + ShortestNum(e.max_steps));
    if (!(e.max_contacts >= 1.0)) Fail("end.max_contacts", "expected a number >= 1, got " + ShortestNum(e.max_contacts));
    if (e.box) {
      const std::string why = BoxCornersOutOfOrder(e.box_min_W, e.box_max_W, false);
      if (!why.empty()) Fail("end.box_max", "expected box_min < box_max in every component, but " + why);
    }
  }

  void BuildTables() {
    c_.databases = s_.databases;
    for (std::size_t i = 0; i < c_.databases.size(); ++i) {
      if (const std::string why = CheckAeroDatabase(c_.databases[i]); !why.empty()) Fail(Indexed("databases", i), why);
      c_.model.tables.Add(c_.databases[i]);
    }
  }

  void BuildDebris() {
    if (s_.debris.empty()) Fail("debris", "expected at least one debris class");
    std::set<std::string> names;
    for (std::size_t k = 0; k < s_.debris.size(); ++k) {
      const DebrisClass& in = s_.debris[k];
      const std::string f = Indexed("debris", k) + ".";
      if (!IsSafeName(in.name)) Fail(f + "name", "invalid debris name \"" + in.name + "\": " + kSafeNameRule);
      if (!names.insert(in.name).second) Fail(f + "name", "a debris class named \"" + in.name + "\" already exists");
      if (in.aero < 0 || in.aero >= static_cast<int>(c_.databases.size())) {
        Fail(f + "aero", "expected an index into the " + std::to_string(c_.databases.size()) +
                             " aero databases, got " + std::to_string(in.aero));
      }
      const AeroDatabase& db = c_.databases[static_cast<std::size_t>(in.aero)];
      DebrisSpec d;
      d.name = in.name;
      d.aero_path = in.aero_path;
      d.aero_id = in.aero;
      Positive(f + "mass", in.mass_kg);
      d.mass_kg = in.mass_kg;
      d.I_B = in.I_B;
      if (const std::string why = CheckInertia(&d.I_B, u_.inertia); !why.empty()) Fail(f + "inertia", why);
      d.ref_area_m2 = in.ref_area_m2.value_or(db.ref_area_m2);
      Positive(f + "ref_area", d.ref_area_m2);
      d.ref_length_m = in.ref_length_m.value_or(db.ref_length_m);
      Positive(f + "ref_length", d.ref_length_m);
      d.ref_lengths_m = {d.ref_length_m, d.ref_length_m, d.ref_length_m};
      if (in.ref_lengths_m) {
        if (in.ref_length_m)
          Fail(f + "ref_length", "give one reference length (ref_length) or one per axis (ref_lengths), not both");
        const Vec3d& l = *in.ref_lengths_m;
        for (int i = 0; i < 3; ++i) {
          const double v = i == 0 ? l.x : i == 1 ? l.y : l.z;
          if (!(v > 0.0)) Fail(f + "ref_lengths", "expected lengths > 0, got " + ShortestNum(v) + " (element " + std::to_string(i + 1) + ")");
        }
        d.ref_lengths_m = l;
        d.ref_length_m = l.y;  // L: the pitch length (unused by the moments then)
      }
      // moments and damping of each axis use its own length when some class has per-axis lengths
      if (d.axis_lengths()) c_.model.dynamics.aero.axis_lengths = true;
      d.cm_offset_B_m = in.cm_offset_B_m;
      d.cd_3dof = in.cd_3dof.value_or(std::numeric_limits<double>::quiet_NaN());
      if (in.cd_3dof) NonNegative(f + "cd_3dof", *in.cd_3dof);
      c_.debris.push_back(std::move(d));
    }
  }

  void BuildReleases() {
    if (s_.releases.empty()) Fail("releases", "expected at least one release");
    const Environment& env = c_.model.env;
    const EndConditions& end = c_.model.end;
    std::set<std::string> ids;
    bool diagonal = true;
    for (std::size_t k = 0; k < s_.releases.size(); ++k) {
      const Release& in = s_.releases[k];
      if (!IsSafeName(in.id)) FailRelease(k, "id", "invalid id \"" + in.id + "\": " + kSafeNameRule);
      if (!ids.insert(in.id).second) FailRelease(k, "id", "duplicate id '" + in.id + "'");
      if (in.debris < 0 || in.debris >= static_cast<int>(c_.debris.size()))
        FailRelease(k, "debris", "expected an index into the " + std::to_string(c_.debris.size()) + " debris classes, got " +
                                     std::to_string(in.debris));
      if ((in.geodetic || in.velocity_ned || in.rates_relative_to_earth) && !env.earth.on)
        FailRelease(k, in.geodetic ? "geodetic" : in.velocity_ned ? "velocity_ned" : "rates_relative_to_earth",
                    "needs the Earth model (Scenario::earth with shape kWgs84 or kRound)");
      const DebrisSpec& deb = c_.debris[static_cast<std::size_t>(in.debris)];
      if (in.frame >= static_cast<int>(s_.motions.size()) || in.frame < -1)
        FailRelease(k, "frame", "expected -1 or an index into the " + std::to_string(s_.motions.size()) + " motions, got " +
                                    std::to_string(in.frame));
      if (in.frame >= 0 && (in.geodetic || in.velocity_ned || in.rates_relative_to_earth))
        FailRelease(k, "frame", "a release in a moving frame gives its state in that frame (not geodetic, NED or "
                                "Earth-relative)");
      // in a moving frame: the frame's pose at the release time carries the state into W
      const bool in_frame = in.frame >= 0;
      const FramePose pose = in_frame ? s_.motions[static_cast<std::size_t>(in.frame)].At(in.time_s) : FramePose{};
      const Vec3d position = in_frame ? pose.PointW(in.position_W)
                             : in.geodetic ? WorldFromGeodetic(env.earth, *in.geodetic)
                                           : in.position_W;
      // absolute time, as end.t_max: a body released at or after it would never fly
      if (!std::isfinite(in.time_s) || !(in.time_s < end.t_max_s))
        FailRelease(k, "time", "release '" + in.id + "' at t = " + ShortestNum(in.time_s) +
                                   " s is not before end.t_max = " + ShortestNum(end.t_max_s) +
                                   " s (both are absolute times): it would not fly");

      // a release that would end before it starts is a mistake in the input; one
      // on the ground within the event tolerance (the round-off of a geodetic
      // altitude of 0) may fly off it, as InitLane lets it
      if (end.ground) {
        const double h = Altitude(env, position);
        if (h < end.ground_altitude_m - end.event_tolerance_m) {
          FailRelease(k, "", "release '" + in.id + "' starts below the ground: altitude " + ShortestNum(h / u_.length) + " " +
                                 u_.length_text + " < end.ground_altitude = " + ShortestNum(end.ground_altitude_m / u_.length) +
                                 " " + u_.length_text);
        }
      }
      if (end.box) {
        const Vec3d& lo = end.box_min_W;
        const Vec3d& hi = end.box_max_W;
        if (position.x < lo.x || position.x > hi.x || position.y < lo.y || position.y > hi.y || position.z < lo.z ||
            position.z > hi.z) {
          FailRelease(k, "", "release '" + in.id + "' starts outside the box [end.box_min, end.box_max]");
        }
      }

      ReleaseSpec r;
      r.id = in.id;
      r.debris_index = in.debris;
      r.where = in.where;
      r.euler_deg = in.euler_deg;
      const BodySpec body = ReleaseBody(k, deb);
      diagonal = diagonal && IsDiagonal(body.I_B);
      BodyState<double>& x = r.init.x0;
      // Euler angles relative to the level frame at the release (local NED with the Earth model), or to the moving frame
      r.q_W_euler = in_frame ? pose.q_WF : LevelFrameAt(env, position);
      if (in_frame) {
        r.frame = in.frame;
        r.p_F = in.position_W, r.v_F = in.velocity, r.w_rel_B = kDegToRad * in.rates_degps;
        x = StateInFrame(pose, r.p_F, r.v_F, in.euler_deg, r.w_rel_B);
      } else {
        x.set_p_W(position);
        x.set_v_W(in.velocity_ned ? Rotate(ToMatrix(LevelFrameAt(env, position)), in.velocity) : in.velocity);
        x.set_q_WB(AttitudeFrom(r.q_W_euler, in.euler_deg));
        // body rates of B relative to inertial space: w_B = w_rel + R_WB^T w_E for Earth-relative ones
        Vec3d w_B = kDegToRad * in.rates_degps;
        if (in.rates_relative_to_earth) w_B = w_B + RotateInv(ToMatrix(x.q_WB()), EarthRateW(env.earth));
        x.set_w_B(w_B);
      }
      r.init.t0_s = in.time_s;
      r.init.params = MakeBody(body);
      c_.releases.push_back(std::move(r));
    }
    // the diagonal fast path only if every body a sample can fly has a diagonal tensor
    // (the dispersions' scale factors keep it so)
    for (int d : s_.dispersions.debris_classes) {
      if (d >= 0 && d < static_cast<int>(c_.debris.size()))
        diagonal = diagonal && IsDiagonal(c_.debris[static_cast<std::size_t>(d)].I_B);
    }
    c_.model.dynamics.inertia_diagonal = diagonal;
  }

  // The body release k flies: its class's, with the release's overrides.
  BodySpec ReleaseBody(std::size_t k, const DebrisSpec& deb) const {
    const Release& in = s_.releases[k];
    BodySpec b = deb;
    if (in.mass_kg) {
      if (!(*in.mass_kg > 0.0)) FailRelease(k, "mass", "expected a number > 0, got " + ShortestNum(*in.mass_kg));
      b.mass_kg = *in.mass_kg;
    }
    if (in.I_B) {
      b.I_B = *in.I_B;
      if (const std::string why = CheckInertia(&b.I_B, u_.inertia); !why.empty()) FailRelease(k, "inertia", why);
    }
    if (in.ref_area_m2) {
      if (!(*in.ref_area_m2 > 0.0)) FailRelease(k, "ref_area", "expected a number > 0, got " + ShortestNum(*in.ref_area_m2));
      b.ref_area_m2 = *in.ref_area_m2;
    }
    if (in.ref_length_m) {
      if (deb.axis_lengths())
        FailRelease(k, "ref_length", "debris class '" + deb.name + "' has per-axis ref_lengths, which one length cannot override");
      if (!(*in.ref_length_m > 0.0)) FailRelease(k, "ref_length", "expected a number > 0, got " + ShortestNum(*in.ref_length_m));
      b.ref_length_m = *in.ref_length_m;
      b.ref_lengths_m = {b.ref_length_m, b.ref_length_m, b.ref_length_m};
    }
    if (in.cm_offset_B_m) b.cm_offset_B_m = *in.cm_offset_B_m;
    if (in.cd_3dof) {
      if (!(*in.cd_3dof >= 0.0)) FailRelease(k, "cd_3dof", "expected a number >= 0, got " + ShortestNum(*in.cd_3dof));
      b.cd_3dof = *in.cd_3dof;
    }
    return b;
  }

  void BuildEnsemble() {
    const MonteCarloSpec& mc = s_.monte_carlo;
    c_.monte_carlo = mc;
    if (mc.enabled) {
      const double n = static_cast<double>(mc.samples);
      if (!(n >= 1.0) || n > kMaxSamples) Fail("monte_carlo.samples", "expected a whole number from 1 to 2^53, got " + ShortestNum(n));
    }
    if (s_.downrange_W) {
      const Vec3d d = *s_.downrange_W;
      const Vec3d up = c_.model.env.up_W();
      const Vec3d horizontal = d - Dot(d, up) * up;
      if (!(Norm(horizontal) > 1e-9 * Norm(d))) {
        Fail("monte_carlo.downrange", "expected a direction with a horizontal component (it defines downrange and the "
                                      "cross-range axis up x downrange), got [" + ShortestNum(d.x) + ", " + ShortestNum(d.y) + ", " +
                                      ShortestNum(d.z) + "]");
      }
      c_.model.downrange_W = d;
    }

    const DispersionSpec& d = s_.dispersions;
    c_.dispersions = d;
    bool any = d.attitude != AttitudeDispersion::kNone || d.RateDispersed() || d.mass_scale || d.inertia_scale ||
               d.cm_offset_scale || !d.debris_classes.empty() || d.release_time_s;
    for (int i = 0; i < 3; ++i) any = any || d.position_m[i] || d.velocity_mps[i];
    if (!any) return;
    if (!mc.enabled) Fail("dispersions", "dispersions need a [monte_carlo] section (samples, seed) to draw them");
    const char* axes[3] = {"x", "y", "z"};
    const char* angles[3] = {"psi", "theta", "phi"};
    for (int i = 0; i < 3; ++i) {
      if (d.position_m[i]) CheckDistribution(std::string("dispersions.position.") + axes[i], *d.position_m[i]);
      if (d.velocity_mps[i]) CheckDistribution(std::string("dispersions.velocity.") + axes[i], *d.velocity_mps[i]);
      if (d.attitude == AttitudeDispersion::kEuler && d.euler_deg[i])
        CheckDistribution(std::string("dispersions.attitude.") + angles[i], *d.euler_deg[i]);
    }
    if (d.rate_magnitude_degps) CheckDistribution("dispersions.rate_magnitude", *d.rate_magnitude_degps);
    // a drawn release time at or past end.t_max ends that sample at once (status time_limit): allowed, as
    // a wide distribution's tail may reach it
    if (d.release_time_s) CheckDistribution("dispersions.release_time", *d.release_time_s);
    if (d.rate_direction_given && d.rate_direction == RateDirection::kNominal && !d.rate_magnitude_degps) {
      Fail("dispersions.rate_direction", "\"nominal\" has no effect without rate_magnitude (the nominal body rates are "
                                         "the release's)");
    }
    if (d.rate_magnitude_degps && d.rate_direction == RateDirection::kNominal) {
      for (const ReleaseSpec& r : c_.releases) {
        if (Norm(r.init.x0.w_B()) == 0.0) {
          Fail(d.rate_direction_given ? "dispersions.rate_direction" : "dispersions.rate_magnitude",
               "release '" + r.id + "' has zero body rates, so the nominal rate direction is undefined; set "
               "dispersions.rate_direction = \"uniform\" (or give every release nonzero body rates)");
        }
      }
    }
    CheckScale("dispersions.mass_scale", d.mass_scale);
    CheckScale("dispersions.inertia_scale", d.inertia_scale);
    CheckScale("dispersions.cm_offset_scale", d.cm_offset_scale);
    if (!d.debris_classes.empty()) {
      std::set<int> seen;
      for (int cls : d.debris_classes) {
        if (cls < 0 || cls >= static_cast<int>(c_.debris.size()) || !seen.insert(cls).second)
          Fail("dispersions.debris.names", "expected distinct indices into the " + std::to_string(c_.debris.size()) +
                                               " debris classes, got " + std::to_string(cls));
      }
      CheckWeights("dispersions.debris.weights", d.debris_cumulative, d.debris_classes.size());
      if (!d.debris_proposal_cumulative.empty()) {
        CheckWeights("dispersions.debris.proposal_weights", d.debris_proposal_cumulative, d.debris_classes.size());
        for (std::size_t i = 0; i < d.debris_classes.size(); ++i) {
          const auto w = [i](const std::vector<double>& c) { return c[i] - (i ? c[i - 1] : 0.0); };
          if (w(d.debris_cumulative) > 0.0 && !(w(d.debris_proposal_cumulative) > 0.0))
            Fail("dispersions.debris.proposal_weights",
                 "every class the ensemble can draw needs a proposal weight > 0 (element " + std::to_string(i + 1) + ")");
        }
      }
    }
    // the exact intervals a precision-driven run stops on count unweighted samples
    if (d.Weighted() && !s_.targets.empty())
      Fail("monte_carlo.target[1]", "a precision-driven run draws from the nominal distributions: its exact "
                                    "intervals count unweighted samples; remove the proposals or the target");
  }

  // Running sums of weights, one per entry: nondecreasing from >= 0, the last one > 0 and finite.
  void CheckWeights(const std::string& field, const std::vector<double>& cumulative, std::size_t count) const {
    if (cumulative.size() != count)
      Fail(field, "expected " + std::to_string(count) + " running sums of weights, got " + std::to_string(cumulative.size()));
    for (std::size_t i = 0; i < count; ++i) {
      if (!(cumulative[i] >= (i == 0 ? 0.0 : cumulative[i - 1])))
        Fail(field, "expected running sums of weights >= 0 (nondecreasing), got " + ShortestNum(cumulative[i]));
    }
    if (!(cumulative.back() > 0.0) || !std::isfinite(cumulative.back()))
      Fail(field, "expected weights summing to a finite number > 0, got " + ShortestNum(cumulative.back()));
  }

  // The parameters Distribution::Sample assumes.
  void CheckDistribution(const std::string& field, const Distribution& d) const {
    auto finite = [&](const char* what, double v) {
      if (!std::isfinite(v)) Fail(field + "." + what, "expected a finite number, got " + ShortestNum(v));
    };
    switch (d.kind) {
      case DistKind::kFixed: finite("value", d.value); break;
      case DistKind::kTruncatedNormal:
      case DistKind::kUniform:
        finite("min", d.min);
        finite("max", d.max);
        if (!(d.min < d.max)) Fail(field + ".max", "expected min < max, got min = " + ShortestNum(d.min) + " and max = " + ShortestNum(d.max));
        if (d.kind == DistKind::kUniform) break;
        [[fallthrough]];
      case DistKind::kNormal:
        finite("mean", d.mean);
        if (!(d.sd > 0.0) || !std::isfinite(d.sd)) Fail(field + ".sd", "expected a number > 0, got " + ShortestNum(d.sd));
        break;
      case DistKind::kLognormal:
        finite("mu", d.mu);
        if (!(d.sigma > 0.0) || !std::isfinite(d.sigma)) Fail(field + ".sigma", "expected a number > 0, got " + ShortestNum(d.sigma));
        break;
      case DistKind::kDiscrete:
        if (d.values.empty()) Fail(field + ".values", "expected at least one value, got an empty array");
        for (double v : d.values) finite("values", v);
        CheckWeights(field + ".weights", d.cumulative, d.values.size());
        break;
    }
    if (d.proposal) {  // importance sampling: a proposal drawn instead, that covers the nominal
      if (d.proposal->proposal) Fail(field + ".proposal", "a proposal has no proposal of its own");
      CheckDistribution(field + ".proposal", *d.proposal);
      if (!d.proposal->Covers(d))
        Fail(field + ".proposal", "the proposal must be able to draw every value the distribution can (its support "
                                  "must cover the nominal's), or the weighted estimates are biased");
    }
  }

  // A multiplicative factor: its distribution may only draw values > 0.
  // (`of` names the proposal in the message: it is located where its quantity is)
  void CheckScale(const std::string& field, const std::optional<Distribution>& dist, const std::string& of = "") const {
    if (!dist) return;
    if (of.empty()) CheckDistribution(field, *dist);
    if (dist->proposal) CheckScale(field, *dist->proposal, "its proposal: ");  // what is drawn must stay > 0 too
    const Distribution& d = *dist;
    const std::string rule = of + "a scale factor must stay > 0";
    switch (d.kind) {
      case DistKind::kFixed:
        if (!(d.value > 0.0)) Fail(field, rule + ", got value = " + ShortestNum(d.value));
        break;
      case DistKind::kUniform:
      case DistKind::kTruncatedNormal:
        if (!(d.min > 0.0)) Fail(field, rule + ": expected min > 0, got min = " + ShortestNum(d.min));
        break;
      case DistKind::kNormal:
        Fail(field, rule + ", but a normal distribution draws values <= 0; use \"truncated_normal\" with min > 0, "
                    "or \"lognormal\"");
      case DistKind::kLognormal: break;
      case DistKind::kDiscrete:
        for (double v : d.values) {
          if (!(v > 0.0)) Fail(field, rule + ", got the value " + ShortestNum(v) + " in values");
        }
        break;
    }
  }

  void BuildOutput() {
    const OutputSettings& in = s_.output;
    OutputSpec& o = c_.output;
    o.dir = in.dir.empty() ? "out/" + c_.name : in.dir;
    o.history = in.history;
    if (in.history_every < 1) Fail("output.history_every", "expected an integer >= 1, got " + std::to_string(in.history_every));
    o.history_every = in.history_every;
    NonNegative("output.history_dt", in.history_dt_s);
    if (in.history_dt_s > 0.0 && in.history_every != 1)
      Fail("output.history_dt", "expected either history_every or history_dt, not both");
    // rows at fixed times: every step of every sample ends on them (the same
    // trajectories whether or not a history is written)
    o.history_dt_s = in.history_dt_s;
    c_.model.integrator.output_dt_s = in.history_dt_s;
    o.history_coefficients = in.history_coefficients;
    // histories are replays: by default every release of a plain case, none of an ensemble
    o.history_samples = in.history_samples.value_or(c_.monte_carlo.enabled ? 0 : c_.releases.size());
    o.paraview = in.paraview;
    Positive("output.animation_dt", in.animation_dt_s);
    o.animation_dt_s = in.animation_dt_s;
    // a frame file per animation_dt over the flight: refuse, before the run, more than the series may have
    const double t_max = c_.model.end.t_max_s;
    const double frames = std::floor(t_max / o.animation_dt_s + 1e-9) + 1;
    if (o.paraview && o.history && o.history_samples > 0 && !(frames <= kMaxAnimationFrames)) {
      Fail("output.animation_dt", "a frame every " + ShortestNum(o.animation_dt_s) + " s up to end.t_max = " + ShortestNum(t_max) +
                                      " s makes " + ShortestNum(frames) + " frame files of paraview/bodies/, more than the limit of " +
                                      ShortestNum(kMaxAnimationFrames) + "; set animation_dt >= " +
                                      ShortestNum(t_max / (kMaxAnimationFrames - 1)) + " (or paraview = false)");
    }
  }

  void BuildStatistics() {
    const StatisticsSpec& st = s_.statistics;
    NonNegative("statistics.bin", st.bin_m);
    NonNegative("statistics.envelope_step", st.envelope_step_m);
    NonNegative("statistics.release_time_bin", st.release_time_bin_s);
    NonNegative("statistics.energy_threshold", st.energy_threshold_J);
    if (st.envelope_stations < 1 || st.envelope_stations > 100000) {
      Fail("statistics.envelope_stations",
           "expected an integer from 1 to 100000, got " + std::to_string(st.envelope_stations));
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < st.zones.size(); ++i) {
      const ZoneSpec& z = st.zones[i];
      const std::string f = Indexed("statistics.zones", i) + ".";
      if (z.name.empty() || z.name.find_first_of(",\"\r\n") != std::string::npos)
        Fail(f + "name", "expected a non-empty name without commas, quotes or line breaks");
      if (!names.insert(z.name).second) Fail(f + "name", "zone name \"" + z.name + "\" is used twice");
      if (z.surface < -1 || z.surface >= static_cast<int>(c_.surface_specs.size()))
        Fail(f + "surface", "expected -1 (the ground) or an index into the " + std::to_string(c_.surface_specs.size()) +
                                " surfaces, got " + std::to_string(z.surface));
      if (const std::string why = BoxCornersOutOfOrder(z.min_W, z.max_W, true); !why.empty())
        Fail(f + "max", "expected max >= min on every axis, but " + why);
    }
    c_.statistics = st;
  }

  // An event of the probabilities (the columns of analysis' EventMatrix) as
  // a target or the auto proposal names it: `event` and `name`, or a surface
  // or zone name alone for its hit (rewritten to the full form).
  void ResolveEvent(const std::string& f, std::string* event, std::string* name) const {
    StatisticsInput columns_of;  // no records: only the event columns
    for (const SurfaceSpec& x : c_.surface_specs) columns_of.surface_names.push_back(x.name);
    for (const ZoneSpec& z : c_.statistics.zones) columns_of.zones.push_back({z.name, z.surface, z.min_W, z.max_W});
    columns_of.energy_threshold_J = c_.statistics.energy_threshold_J;
    const EventMatrix m = SampleEvents(columns_of);
    if (name->empty()) {  // event = "vehicle": a surface (or the ground), or a zone
      const bool hit = m.Find("hit", *event) >= 0, zone = m.Find("zone", *event) >= 0;
      if (hit && zone)
        Fail(f, "\"" + *event + "\" is both a surface and a zone: write event = \"hit\" or \"zone\" and name = \"" +
                    *event + "\"");
      if (!hit && !zone) {
        std::string names = "\"ground\"";
        for (std::size_t c = 0; c < m.columns(); ++c)
          if ((m.event[c] == "hit" || m.event[c] == "zone") && m.name[c] != "ground") names += ", \"" + m.name[c] + "\"";
        Fail(f, "unknown event \"" + *event + "\"; expected a surface or zone name (" + names +
                    "), or event = \"hit\", \"zone\", \"energy\" or \"end\" with a name");
      }
      *name = *event;
      *event = hit ? "hit" : "zone";
    } else if (m.Find(*event, *name) < 0) {
      if (*event != "hit" && *event != "zone" && *event != "energy" && *event != "end")
        Fail(f, "unknown event kind \"" + *event + "\"; expected \"hit\", \"zone\", \"energy\" or \"end\"");
      if (*event == "energy" && !(c_.statistics.energy_threshold_J > 0.0))
        Fail(f, "an energy " + std::string(f.find("target") != std::string::npos ? "target" : "event") +
                    " needs [statistics] energy_threshold");
      std::string names;
      for (std::size_t c = 0; c < m.columns(); ++c)
        if (m.event[c] == *event) names += (names.empty() ? "\"" : ", \"") + m.name[c] + "\"";
      Fail(f, "no " + *event + " event named \"" + *name + "\"; expected one of " + names);
    }
  }

  // [monte_carlo] target: each names an event of the probabilities and a goal
  void BuildTargets() {
    c_.targets = s_.targets;
    std::vector<PrecisionTargetSpec>& targets = c_.targets;
    if (targets.empty()) return;
    if (!c_.monte_carlo.enabled) Fail("monte_carlo.target[1]", "a target needs a [monte_carlo] ensemble to draw from");
    for (std::size_t i = 0; i < targets.size(); ++i) {
      PrecisionTargetSpec& t = targets[i];
      const std::string f = Indexed("monte_carlo.target", i);
      if ((t.half_width > 0.0) == (t.rel_half_width > 0.0))
        Fail(f, "expected one of half_width (of the probability) or rel_half_width (of the estimate) > 0");
      if (!(t.half_width < 0.5 && t.rel_half_width < 1.0))
        Fail(f, "expected half_width < 0.5 or rel_half_width < 1");
      ResolveEvent(f, &t.event, &t.name);
    }
  }

  // [monte_carlo] auto_proposal: its event, and something to adapt
  void BuildAutoProposal() {
    c_.auto_proposal = s_.auto_proposal;
    if (!c_.auto_proposal) return;
    AutoProposalSpec& a = *c_.auto_proposal;
    const std::string f = "monte_carlo.auto_proposal";
    if (!c_.monte_carlo.enabled) Fail(f, "an automatic proposal needs a [monte_carlo] ensemble to draw from");
    if (!c_.targets.empty())
      Fail(f, "a precision-driven run draws from the nominal distributions: remove the target or the auto_proposal");
    if (a.pilot < 100 || a.iterations < 1 || a.min_events < 1 || !(a.smoothing > 0.0 && a.smoothing <= 1.0))
      Fail(f, "expected pilot >= 100, iterations >= 1, min_events >= 1 and smoothing in (0, 1]");
    const DispersionSpec& d = c_.dispersions;
    bool any = !d.debris_classes.empty() || d.rate_magnitude_degps || d.mass_scale || d.inertia_scale ||
               d.cm_offset_scale || d.release_time_s;
    for (int i = 0; i < 3; ++i) any = any || d.position_m[i] || d.velocity_mps[i] || d.euler_deg[i];
    if (!any) Fail(f, "nothing to adapt: no [dispersions] quantity with a distribution (a uniform attitude or rate "
                      "direction takes no proposal)");
    ResolveEvent(f, &a.event, &a.name);
  }

  const Scenario& s_;
  const Units u_;  // of the scenario's outputs and messages
  Case c_;
};

}  // namespace

Case BuildModel(const Scenario& s) { return Builder(s).Build(); }

}  // namespace dtraj
