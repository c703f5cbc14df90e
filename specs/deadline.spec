// deadline.spec: bounded-time operators (docs/language.md, "Bounded operators") on the
// double integrator: reach the dock within 10 s, and stay near it for 20 s after.

const a_max = 1.0;

system vehicle {
  state x in [-40, 40];
  state v in [-5, 5];
  input u in [-a_max, a_max];
  x' = v;
  v' = u;
}

prop dock = x in [-5, 5] & v in [-1, 1];
prop near = x in [-20, 20];

spec reach_dock     = F[0, 10] dock;                    // both backends
spec dock_then_stay = F[0, 10] (dock & G[0, 20] near);  // a temporal operand: hz only

horizon 30;                                             // seconds

backend hj { grid = [81, 51]; time_samples = 31; }      // windows: whole sample intervals (1 s)
backend hz { dt = 0.5; }                                // windows: whole steps of dt
