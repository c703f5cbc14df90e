// discrete_next.spec: a discrete-time double integrator (zero-order hold of
// x' = v, v' = u over 0.5 s) with next-step requirements. `logic ltl;` pins
// discrete time, where X (next) means "after one step".

logic ltl;

const h = 0.5;                        // sampling time of the discretization (s)

system cart {
  state x in [-10, 10];
  state v in [-2, 2];
  input u in [-1, 1];
  x+ = x + h*v + h^2/2 * u;
  v+ = v + h*u;
}

prop safe = x in [-8, 8];
prop home = x in [-1, 1] & v in [-0.5, 0.5];

spec two_steps = safe & X (safe & X home);   // home in exactly two steps, safe on the way
spec park      = safe U home;                // reach home while staying safe
spec settle    = safe U (home & X home);     // reach home safely, still home one step later

horizon 20;                                  // steps

backend hz { reduction = exact; }
