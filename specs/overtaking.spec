// overtaking.spec: the paper's case study (V.C). A kinematic bicycle overtakes a
// slow car that drives at 16 m/s in the right lane (y < 0), 0..40 m ahead of the
// origin at t = 0, and must end up in the right lane ahead of it.
//
// Horizon 15 s: the ego car is at most 14 m/s faster than the slow car, so from
// 20 m behind it needs about 4.3 s to gain the 60 m to the goal, plus two lane
// changes; 15 s leaves room for slower starts (v = 10 m/s must first accelerate)
// and keeps x in [-50, 350]: at t = 15 the goal begins at x = 16*15 + 40 = 280.
// It is also the horizon of the peer measurements in DESIGN.md §8.

logic ltl_ct;                        // continuous time; the dynamics are nonlinear (HJ only)

const L = 2.7;                       // wheelbase (m)
param v_slow = 16;                   // the slow car's speed (m/s): change it online,
param gap = 40;                      // and its length ahead of x = v_slow*t (m)

system bicycle {
  state x in [-50, 350];             // position along the road (m)
  state y in [-3.5, 3.5];            // lateral position: right lane y < 0, left lane y > 0
  state theta in [-0.5, 0.5];        // heading (rad)
  state v in [10, 30];               // speed (m/s)
  input a in [-2, 2];                // acceleration (m/s^2)
  input delta in [-0.3, 0.3];        // steering angle (rad)
  x' = v * cos(theta);
  y' = v * sin(theta);
  theta' = v * tan(delta) / L;
  v' = a;
}

prop d    = 0 <= x - v_slow*t <= gap & y < 0;            // the slow car ahead
prop goal = x - v_slow*t > gap & y < 0;                   // ahead of it, back in the right lane

// Lane keeping: near the road edges the car must be nearly aligned with the
// road; in the middle band it may be turning to switch lanes.
prop right  = y in [-3.5, -0.5] & theta in [-0.15, 0.15];
prop left   = y in [0.5, 3.5] & theta in [-0.15, 0.15];
prop switch = y in [-2, 2];

spec task = (!d & (right | left | switch)) U goal;

horizon 15;

backend hj { grid = [201, 11, 13, 31]; accuracy = first; integrator = rk1; time_samples = 31; }  // first order in space and time, like hj_reachability's "low"
