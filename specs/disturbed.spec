// disturbed.spec: the double integrator of the paper under a bounded wind gust
// w acting on the acceleration. The controller picks u knowing the worst case
// of w (control is existential, the disturbance universal), so the safe set is
// smaller than without wind. Disturbances are HJ-only for now.

const a_max = 1.0;
const gust  = 0.2;                   // m/s^2

system windy_vehicle {
  state x in [-100, 100];
  state v in [-10, 10];
  input u in [-a_max, a_max];
  disturbance w in [-gust, gust];
  x' = v;
  v' = u + w;
}

prop p = x in [-50, 50];

spec safe = G p;

horizon 20;

backend hj { grid = [81, 81]; accuracy = weno5; }
