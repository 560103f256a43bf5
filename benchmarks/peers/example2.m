% Paper example 2 in GNU Octave (control package), timed: the LQR-surface design chain and the
% 15-s closed-loop RK4 run at 1 ms. Called by benchmarks/compare_peers.sh:
%   octave-cli --norc -q example2.m REFERENCE_TRAJECTORY_CSV
% Prints "version", "design_s", "simulate_s" (median seconds) and "max_abs_dx", "max_abs_du",
% the largest state and input differences from smc's trajectory.csv of the same run.
1;
pkg load control;

function [A, B, lo, hi] = aircraft()
  A_lo = [-0.0149, -41.8, 0, -32.17, 0; -0.0001, -0.523, 0.9985, -0.0018, 0;
          0, -3.79, -0.422, 0, 0; 0, 0, 1, 0, 0; 0, -568.1, 0, 568.1, 0];
  B_lo = [0, 13.71; -0.045, 0; -4.712, -0.0019; 0, 0; 0, 0];
  A_act = [-20, 0, 0; 0, 0, 1; 0, -20, -21];
  B_act = [20, 0; 0, 0; 0, 10];
  C_act = [1, 0, 0; 0, 1, 0];
  A = [A_lo, B_lo * C_act; zeros(3, 5), A_act];
  B = [zeros(5, 2); B_act];
  lo = -25 * pi / 180;
  hi = 15 * pi / 180;
end

% The chain of smc::design_controller: regular form, LQR surface (Eqs. 10'-14), unit-vector law
% (L, P1, M, N), G_unit, closed-loop poles, command-generator feedforward for h.
function d = design(A, B)
  n = rows(A); m = columns(B); r = n - m;
  [Qb, Rb] = qr(B);
  T = [Qb(:, m+1:n)'; Qb(:, 1:m)'];
  B2 = Rb(1:m, :);
  TA = T * A * T';
  A11 = TA(1:r, 1:r); A12 = TA(1:r, r+1:n); A21 = TA(r+1:n, 1:r); A22 = TA(r+1:n, r+1:n);
  Qt = T * eye(n) * T';
  Q11 = Qt(1:r, 1:r); Q12 = Qt(1:r, r+1:n); Q21 = Qt(r+1:n, 1:r); Q22 = Qt(r+1:n, r+1:n);
  Q22 = (Q22 + Q22') / 2;
  W = Q22 \ Q21;
  Qs = Q11 - Q12 * W; Qs = (Qs + Qs') / 2;
  [P, sliding_poles] = care(A11 - A12 * W, A12, Qs, Q22);
  K = Q22 \ (Q21 + A12' * P);
  G = [K, eye(m)] * T;
  Lam3s = -3 * eye(m);
  Lam1 = A11 - A12 * K;
  Lam2 = K * Lam1 + A21 - A22 * K;
  Lam3 = K * A12 + A22;
  Theta = B2 \ [Lam2, Lam3 - Lam3s];
  T2T = T; T2T(r+1:n, :) += K * T(1:r, :);
  d.L = -Theta * T2T;
  d.P1 = lyap(Lam3s', eye(m));
  d.M = d.P1 * T2T(r+1:n, :);
  d.N = -B2 \ d.M;
  d.G = G;
  d.G_unit = (G * B) \ G;
  d.poles = eig(A + B * d.L);
  d.sliding_poles = sliding_poles;
  H = zeros(1, n); H(5) = 1;
  z = [A, B; H, 0, 0] \ [zeros(n, 1); 1];   % minimum norm (underdetermined)
  d.F = z(n+1:end) - d.L * z(1:n);
end

% RK4 at dt with the input held, u = L x + F r + rho N x / (|M x| + delta), every step logged.
function log = simulate(A, B, lo, hi, d)
  dt = 1e-3; steps = 15000; rho = 10; delta = 0.5;
  c = [A(1:5, 6); 0; 0; 0];  % the clamp acts on the airframe's column of the deflection
  L = d.L; F = d.F; M = d.M; N = d.N;
  x = zeros(8, 1); u = zeros(2, 1);
  log = zeros(steps + 1, 11);
  for k = 0:steps
    t = k * dt;
    if k < steps
      rr = 50 * min(max(t, 0), 4);
      u = L * x + F * rr + (rho / (norm(M * x) + delta)) * (N * x);
    end
    log(k + 1, :) = [t, x', u'];
    if k == steps, break; end
    k1 = A * x + B * u + c * (min(max(x(6), lo), hi) - x(6));
    y = x + 0.5 * dt * k1;
    k2 = A * y + B * u + c * (min(max(y(6), lo), hi) - y(6));
    y = x + 0.5 * dt * k2;
    k3 = A * y + B * u + c * (min(max(y(6), lo), hi) - y(6));
    y = x + dt * k3;
    k4 = A * y + B * u + c * (min(max(y(6), lo), hi) - y(6));
    x = x + (dt / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  end
end

args = argv();
control = pkg('list', 'control');
printf('version GNU Octave %s, control %s\n', version(), control{1}.version);
[A, B, lo, hi] = aircraft();
d = design(A, B);
% Design: rounds of about 0.2 s, median per design.
reps = 50;
tic; for i = 1:reps, d = design(A, B); end; per = toc / reps;
reps = max(1, round(0.2 / per));
times = zeros(7, 1);
for j = 1:7
  tic; for i = 1:reps, d = design(A, B); end; times(j) = toc / reps;
end
printf('design_s %.9g\n', median(times));
log = simulate(A, B, lo, hi, d);
times = zeros(5, 1);
for j = 1:5
  tic; log = simulate(A, B, lo, hi, d); times(j) = toc;
end
printf('simulate_s %.9g\n', median(times));
if numel(args) >= 1
  ref = dlmread(args{1}, ',', 1, 0);
  printf('max_abs_dx %.3g\n', max(max(abs(ref(:, 2:9) - log(:, 2:9)))));
  printf('max_abs_du %.3g\n', max(max(abs(ref(1:end-1, 10:11) - log(1:end-1, 10:11)))));
end
