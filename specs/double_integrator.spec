// double_integrator.spec
// No `logic` line: each backend uses its own fragment (hj: ltl_ct, continuous-time
// LTL without X; hz: ltl, discrete time). `logic ltl_ct;` would pin the spec to one.

const a_max = 1.0;

system vehicle {
  state x in [-100, 100];
  state v in [-10, 10];
  input u in [-a_max, a_max];
  x' = v;                            // continuous time: dx/dt
  v' = u;
}

prop p = x in [-50, 50];

spec safe  = G p;                    // paper V.A
spec recur = G F p;                  // paper V.B

horizon 40;                          // seconds: time t runs over [0, 40] for every backend

backend hj { grid = [91, 91]; accuracy = weno5; }   // numerics only: how, not what
backend hz { dt = 0.5; }
