// The two-grain restitution and contact time the engine integrates at a given t_c/dt, against the linear
// spring-dashpot's exact values: one head-on collision of two unit-mass grains at relative speed 1 (no
// gravity, no spin), for each t_c/dt on the command line.
//   restitution_bench KN E TC_OVER_DT...   ->  one line per t_c/dt: t_c/dt restitution relative_error duration_error
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/contact_model.hpp"
#include "core/engine.hpp"

using namespace booming::core;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: restitution_bench KN E TC_OVER_DT...\n");
    return 2;
  }
  const double kn = std::atof(argv[1]);
  const double e = std::atof(argv[2]);
  ContactParams contact;
  contact.kn = kn;
  contact.kt = 2.0 * kn / 7.0;
  contact.gammaN = dampingForRestitution(kn, e);
  contact.gammaT = 0.0;
  contact.mu = 0.5;
  const double tc = collisionTime(kn, contact.gammaN, 0.5);
  std::printf("# kn %g, e_n %g, t_c %.6g sqrt(d/g)\n# tc_over_dt restitution relative_error duration_relative_error\n", kn, e, tc);
  for (int a = 3; a < argc; ++a) {
    const double steps = std::atof(argv[a]);
    Particles p;
    const double gap = 1e-3;
    p.add(1, 5.0 - 0.5 - gap / 2, 5.0, 5.0, 0.5, 1.0, false);
    p.add(2, 5.0 + 0.5 + gap / 2, 5.0, 5.0, 0.5, 1.0, false);
    p.vx[0] = 0.5;
    p.vx[1] = -0.5;
    EngineConfig config;
    config.contact = contact;
    config.gravity.setZero();
    config.dt = tc / steps;
    config.skin = 0.05;
    Engine engine(p, Box{10.0, 10.0, 10.0}, config);
    engine.setup();
    int inContact = 0;
    bool touched = false;
    for (int s = 0; s < 10000000; ++s) {
      engine.run(1);
      const Particles& q = engine.particles();
      const bool touching = std::fabs(q.x[1] - q.x[0]) < 1.0;
      inContact += touching;
      touched = touched || touching;
      if (touched && !touching) break;
    }
    const Particles& q = engine.particles();
    const double restitution = std::fabs(q.vx[1] - q.vx[0]);
    std::printf("%g %.8f %.3e %.3e\n", steps, restitution, (restitution - e) / e, (inContact * config.dt - tc) / tc);
  }
  return 0;
}
