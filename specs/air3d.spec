// air3d.spec: the Air3D pursuit-evasion game (Mitchell's ToolboxLS benchmark and
// hj_reachability's quickstart). Two Dubins cars at equal speed; the state is the
// pursuer's position relative to the evader, in the evader's frame, and the relative
// heading ψ. The evader turns (the input, existential), the pursuer turns too (the
// disturbance, universal). Capture is a distance of at most 5.

const v_evader  = 5;
const v_pursuer = 5;
const w_evader  = 1;                 // turn rates (rad/s)
const w_pursuer = 1;
const radius    = 5;                 // capture radius

system air3d {
  state x in [-6, 20] open;          // windows of unbounded axes: the pursuer may be
  state y in [-10, 10] open;         // anywhere, hj extrapolates beyond the grid
  state ψ in [0, 2*pi] periodic;
  input u in [-w_evader, w_evader];
  disturbance d in [-w_pursuer, w_pursuer];
  x' = -v_evader + v_pursuer * cos(ψ) + u * y;
  y' = v_pursuer * sin(ψ) - u * x;
  ψ' = d - u;
}

prop capture = sqrt(x^2 + y^2) <= radius;

spec safe = G !capture;              // the evader avoids capture for the whole horizon

horizon 2.8;

backend hj { grid = [51, 40, 50]; accuracy = weno5; integrator = rk3; }
