// dubins_reach_avoid.spec: a Dubins car at constant speed steers around a square
// obstacle to a goal box. The heading is periodic: theta = -pi and theta = pi are
// the same direction.

const speed = 1.0;                   // m/s
const w_max = 1.0;                   // maximum turn rate (rad/s): turning radius 1 m

system dubins {
  state x in [-5, 5];
  state y in [-5, 5];
  state theta in [-pi, pi] periodic;
  input w in [-w_max, w_max];
  x' = speed * cos(theta);
  y' = speed * sin(theta);
  theta' = w;
}

prop obstacle = x in [-1, 1] & y in [-1, 1];
prop goal     = x in [3, 4] & y in [-0.5, 0.5];

spec reach_avoid = !obstacle U goal;   // reach the goal, never touching the obstacle before

horizon 12;                            // the far corner is ~9 m away, plus turning

backend hj { grid = [61, 61, 41]; accuracy = weno5; time_samples = 25; }
