// bicycle5d.spec: a Bicycle5D-like car (pyspect's CDC24 case: x, y, yaw, steering
// angle, speed; inputs steering rate and acceleration) reaches a goal box around a
// square obstacle. bench/scale.py runs it on its 61×46×31×7×11 grid (6.7 M points).

const L = 0.32;                          // wheelbase (m), a 1/10-scale car

system bicycle5d {
  state x in [-3, 3];
  state y in [-2.25, 2.25];
  state yaw in [-pi, pi] periodic;
  state delta in [-0.4, 0.4];            // steering angle (rad)
  state v in [0, 1];                     // speed (m/s)
  input steer in [-1, 1];                // steering rate (rad/s)
  input accel in [-0.5, 0.5];            // acceleration (m/s^2)
  x' = v * cos(yaw);
  y' = v * sin(yaw);
  yaw' = v * tan(delta) / L;
  delta' = steer;
  v' = accel;
}

prop obstacle = x in [-0.5, 0.5] & y in [-0.5, 0.5];
prop goal     = x in [1.5, 2.5] & y in [-0.5, 0.5] & v in [0, 0.5];

spec reach_avoid = !obstacle U goal;

horizon 3;

backend hj { grid = [61, 46, 31, 7, 11]; accuracy = first; integrator = rk1; time_samples = 7; }
