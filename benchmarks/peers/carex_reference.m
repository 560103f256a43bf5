% Writes tests/data/carex_octave.json: examples of the CAREX collection (Abels & Benner, "CAREX -
% A collection of benchmark examples for continuous-time algebraic Riccati equations (version
% 2.0)", SLICOT Working Note 1999-14; the generator is SLICOT's BB01AD) with the solution X of
% GNU Octave's care (control package: SLICOT SB02OD) and its normalized residual
%   ||A'X + XA - XGX + Q||_F / (||Q||_F + 2 ||A||_F ||X||_F + ||G||_F ||X||_F^2), G = B R^-1 B'.
% For tests/framework/linalg/care_carex_test.cc. The matrices are built here as BB01AD builds
% them (data files of examples 1.3-1.5 written out), at the default parameters and at
% ill-conditioned settings. Run from the repository root with Debian's octave and
% octave-control (not installed by scripts/setup.sh):
%
%     octave --no-gui --quiet benchmarks/peers/carex_reference.m > tests/data/carex_octave.json
%
% Never edit a number in the JSON to make a test pass.

1;
pkg load control

function s = json_num(v)
  if isnan(v)
    s = 'null';
  else
    s = sprintf('%.17g', v);
  end
end

function s = json_rows(M)
  parts = cell(1, size(M, 1));
  for i = 1:size(M, 1)
    parts{i} = ['[' strjoin(arrayfun(@json_num, M(i, :), 'UniformOutput', false), ', ') ']'];
  end
  s = ['[' strjoin(parts, ', ') ']'];
end

function v = control_version()
  [~, info] = pkg('list', 'control');
  v = info{1}.version;
end

function r = residual(A, B, Q, R, X)
  G = B * (R \ B');
  res = A' * X + X * A - X * G * X + Q;
  r = norm(res, 'fro') / (norm(Q, 'fro') + 2 * norm(A, 'fro') * norm(X, 'fro') + ...
                          norm(G, 'fro') * norm(X, 'fro')^2);
end

function c = mk(name, note, parameter, A, B, Q, R, Xexact)
  c = struct('name', name, 'note', note, 'parameter', parameter, 'A', A, 'B', B, 'Q', Q, ...
             'R', R, 'Xexact', Xexact);
end

% ---- the examples ----
cases = {};
% 1.1 Laub 1979, Ex. 1.
cases{end + 1} = mk('1.1', 'Laub 1979, Ex.1', NaN, [0 1; 0 0], [0; 1], [1 0; 0 2], 1, [2 1; 1 2]);
% 1.2 Laub 1979, Ex. 2.
t = 1 + sqrt(2);
cases{end + 1} = mk('1.2', 'Laub 1979, Ex.2: uncontrollable-unobservable data', NaN, ...
                    [4 3; -4.5 -3.5], [1; -1], [9 6; 6 4], 1, [9 * t 6 * t; 6 * t 4 * t]);
% 1.3 Beale/Shafai 1989: L-1011 aircraft (BB01103.dat).
A = [0 1 0 0; 0 -1.89 0.39 -5.53; 0 -0.034 -2.98 2.43; 0.034 -0.0011 -0.99 -0.21];
B = [0 0; 0.36 -1.6; -0.95 -0.032; 0.03 0];
Q = [2.313 2.727 0.688 0.023; 2.727 4.271 1.148 0.323; 0.688 1.148 0.313 0.102; ...
     0.023 0.323 0.102 0.083];
cases{end + 1} = mk('1.3', 'Beale/Shafai 1989: model of L-1011 aircraft', NaN, A, B, Q, eye(2), []);
% 1.4 Bhattacharyya et al. 1983: binary distillation column (BB01104.dat).
A = zeros(8);
A(1, 1:2) = [-0.991 0.529];
A(2, 1:3) = [0.522 -1.051 0.596];
A(3, 2:4) = [0.522 -1.118 0.596];
A(4, 3:5) = [0.522 -1.548 0.718];
A(5, 4:6) = [0.922 -1.64 0.799];
A(6, 5:7) = [0.922 -1.721 0.901];
A(7, 6:8) = [0.922 -1.823 1.021];
A(8, 7:8) = [0.922 -1.943];
B = [3.84e-3 -2.88e-3; 4e-3 -3.04e-3; 3.76e-2 -2.8e-3; 3.08e-3 -2.32e-3; 2.36e-3 -3.32e-3; ...
     2.88e-3 -3.82e-3; 3.08e-3 -4.12e-3; 3e-3 -3.96e-3];
Q = eye(8);
Q(1, 5) = 0.5; Q(5, 1) = 0.5; Q(1, 8) = 0.1; Q(8, 1) = 0.1; Q(2, 5) = 0.1; Q(5, 2) = 0.1;
Q(3, 6) = 0.5; Q(6, 3) = 0.5; Q(5, 5) = 0.1; Q(6, 6) = 0.1; Q(7, 7) = 0.1; Q(8, 8) = 0.1;
Q(4, 4) = 1;
cases{end + 1} = mk('1.4', 'Bhattacharyya et al. 1983: binary distillation column', NaN, A, B, Q, ...
                    eye(2), []);
% 1.5 Patnaik et al. 1980: tubular ammonia reactor (BB01105.dat), C = W = R = I.
A = [-4.019 5.12 0 0 -2.082 0 0 0 0.87; -0.346 0.986 0 0 -2.34 0 0 0 0.97; ...
     -7.909 15.407 -4.069 0 -6.45 0 0 0 2.68; -21.816 35.606 -0.339 -3.87 -17.8 0 0 0 7.39; ...
     -60.196 98.188 -7.907 0.34 -53.008 0 0 0 20.4; 0 0 0 0 94 -147.2 0 53.2 0; ...
     0 0 0 0 0 94 -147.2 0 0; 0 0 0 0 0 12.8 0 -31.6 0; 0 0 0 0 12.8 0 0 18.8 -31.6];
B = [0.01 -0.011 -0.151; 0.003 -0.021 0; 0.009 -0.059 0; 0.024 -0.162 0; 0.068 -0.445 0; ...
     zeros(4, 3)];
cases{end + 1} = mk('1.5', 'Patnaik et al. 1980: tubular ammonia reactor', NaN, A, B, eye(9), ...
                    eye(3), []);
% 2.1 Arnold/Laub 1984, Ex. 1: (A, B) unstabilizable as eps -> 0 (default 1e-6).
for e = [1e-6 1e-10]
  tt = hypot(1, e);
  X = [(1 + tt) / e^2, 1 / (2 + tt); 1 / (2 + tt), 0];
  X(2, 2) = (1 - e * X(1, 2)) * (1 + e * X(1, 2)) / 4;
  cases{end + 1} = mk('2.1', 'Arnold/Laub 1984, Ex.1: (A,B) unstabilizable as EPS -> 0', e, ...
                      diag([1 -2]), [e; 0], ones(2), 1, X);
end
% 2.2 Arnold/Laub 1984, Ex. 3: control weighting singular as eps -> 0 (default 1e-8).
for e = [1e-8 1e-12]
  C = [10 100];
  cases{end + 1} = mk('2.2', 'Arnold/Laub 1984, Ex.3: R singular as EPS -> 0', e, ...
                      diag([-0.1 -0.02]), [0.1 0; 0.001 0.01], C' * C, [1 + e 1; 1 1], []);
end
% 2.3 Kenney/Laub/Wette 1989, Ex. 2: ill conditioned as eps -> oo (default 1e6).
for e = [1e6 1e9]
  tt = sqrt(1 + 2 * e);
  cases{end + 1} = mk('2.3', 'Kenney/Laub/Wette 1989, Ex.2: ARE ill conditioned for EPS -> oo', ...
                      e, [0 e; 0 0], [0; 1], eye(2), 1, [tt / e 1; 1 tt]);
end
% 2.4 Bai/Qian 1994: ill-conditioned Hamiltonian as eps -> 0 (default 1e-7).
for e = [1e-7 1e-10]
  tt = e + 1;
  x11 = (2 * tt + sqrt(2) * (sqrt(tt^2 + 1) + e)) / 2;
  x21 = x11 / (x11 - tt);
  cases{end + 1} = mk('2.4', 'Bai/Qian 1994: ill-conditioned Hamiltonian for EPS -> 0', e, ...
                      [tt 1; 1 tt], eye(2), e^2 * eye(2), eye(2), [x11 x21; x21 x11]);
end
% 2.5 Laub 1992: H-infinity problem, Hamiltonian eigenvalues +-eps +- i (default 0: on the
% imaginary axis, no stabilizing solution).
for e = [0 1e-6 1]
  cases{end + 1} = mk('2.5', 'Laub 1992: H-infinity problem, eigenvalues +/- EPS +/- i', e, ...
                      [3 - e 1; 4 2 - e], [1; 1], [4 * e - 11, 2 * e - 5; 2 * e - 5, 2 * e - 2], ...
                      1, [2 1; 1 1]);
end
% 2.6 Petkov et al. 1987: increasingly badly scaled Hamiltonian as eps -> oo (default 1e6).
for e = [1e6 1e8]
  V = eye(3) - 2 / 3 * ones(3);
  tt = e^2;
  Xd = diag([tt + sqrt(tt^2 + 1), 2 * tt + sqrt(4 * tt^2 + e), 3 * tt + e * sqrt(9 * tt + 1)]);
  cases{end + 1} = mk('2.6', 'Petkov et al. 1987: badly scaled Hamiltonian as EPS -> oo', e, ...
                      V * diag([e 2 * e 3 * e]) * V, eye(3), V * diag([1 / e 1 e]) * V, ...
                      e * eye(3), V * Xd * V);
end
% 2.7 Chow/Kokotovic 1976: magnetic tape control system (default 1e-6).
for e = [1e-6 1e-8]
  A = zeros(4);
  A(1, 2) = 0.4; A(2, 3) = 0.345; A(3, 2) = -0.524 / e; A(3, 3) = -0.465 / e;
  A(3, 4) = 0.262 / e; A(4, 4) = -1 / e;
  cases{end + 1} = mk('2.7', 'Chow/Kokotovic 1976: magnetic tape control system', e, A, ...
                      [0; 0; 0; 1 / e], diag([1 0 1 0]), 1, []);
end
% 2.8 Arnold/Laub 1984, Ex. 2: poor separation of the closed-loop spectrum as eps -> 0.
for e = [1e-6 1e-10]
  A = [-e 1 0 0; -1 -e 0 0; 0 0 e 1; 0 0 -1 e];
  cases{end + 1} = mk('2.8', 'Arnold/Laub 1984, Ex.2: poor sep. of closed-loop spectrum', e, ...
                      A, ones(4, 1), ones(4), 1, []);
end
% 3.1 Laub 1979, Ex. 4: string of l high speed vehicles, n = 2l - 1 (default l = 20).
for l = [5 20]
  n = 2 * l - 1;
  A = zeros(n); B = zeros(n, l); C = zeros(l - 1, n);
  for i = 1:n
    if mod(i, 2) == 1
      A(i, i) = -1; B(i, (i + 1) / 2) = 1;
    else
      A(i, i - 1) = 1; A(i, i + 1) = -1; C(i / 2, i) = 1;
    end
  end
  cases{end + 1} = mk('3.1', 'Laub 1979, Ex.4: string of high speed vehicles (l)', l, A, B, ...
                      10 * (C' * C), eye(l), []);
end
% 3.2 Laub 1979, Ex. 5: circulant matrices (default n = 64).
for n = [8 64]
  A = -2 * eye(n) + diag(ones(n - 1, 1), 1) + diag(ones(n - 1, 1), -1);
  A(1, n) = 1; A(n, 1) = 1;
  w = cos(2 * pi / n * (0:n - 1))';
  d = -2 + 2 * w + sqrt(5 + 4 * w .* (w - 2));
  x = cos(2 * pi / n * (0:n - 1)' * (0:n - 1)) * d / n;
  X = toeplitz(x);
  cases{end + 1} = mk('3.2', 'Laub 1979, Ex.5: circulant matrices (n)', n, A, eye(n), eye(n), ...
                      eye(n), X);
end
% 4.1 Laub 1979, Ex. 6: ill conditioned as n grows (q = r = 1; default n = 21).
for n = [6 12 21]
  A = diag(ones(n - 1, 1), 1);
  B = zeros(n, 1); B(n) = 1;
  Q = zeros(n); Q(1, 1) = 1;
  cases{end + 1} = mk('4.1', 'Laub 1979, Ex.6: ill-conditioned Riccati equation (n)', n, A, B, ...
                      Q, 1, []);
end
% 4.2 Rosen/Wang 1992: LQ control of 1-D heat flow (a = 0.01, b = c = 1, [0.2, 0.3]; default
% n = 100).
for n = [10 12 100]
  a = 0.01; bb = 1; cc = 1; b1r = 0.2; b2r = 0.3; c1r = 0.2; c2r = 0.3;
  ap = n + 1;
  K = a * ap * (diag(-2 * ones(n, 1)) + diag(ones(n - 1, 1), 1) + diag(ones(n - 1, 1), -1));
  M = (diag(4 * ones(n, 1)) + diag(ones(n - 1, 1), 1) + diag(ones(n - 1, 1), -1)) / (6 * ap);
  B = zeros(n, 1); C = zeros(1, n);
  for i = 1:n
    for k = 1:2
      if k == 1
        lo = max((i - 1) / ap, b1r); hi = min((i + 1) / ap, b2r);
      else
        lo = max((i - 1) / ap, c1r); hi = min((i + 1) / ap, c2r);
      end
      v = 0;
      if lo < hi
        v = hi - lo;
        tmp = min(hi, i / ap);
        if lo < tmp
          v = v + ap * (tmp^2 - lo^2) / 2 + i * (lo - tmp);
        end
        tmp = max(lo, i / ap);
        if tmp < hi
          v = v - ap * (hi^2 - tmp^2) / 2 - i * (tmp - hi);
        end
      end
      if k == 1
        B(i) = v;
      else
        C(i) = v;
      end
    end
  end
  cases{end + 1} = mk('4.2', 'Rosen/Wang 1992: lq control of 1-dimensional heat flow (n)', n, ...
                      M \ K, M \ (bb * B), (cc * C)' * (cc * C), 1, []);
end
% 4.3 Hench et al. 1995: coupled springs, dashpots and masses (mu = 4, delta = 4, kappa = 1;
% n = 2l, default l = 30).
for l = [5 6 30]
  mu = 4; delta = 4; kappa = 1;
  n = 2 * l;
  A = zeros(n);
  A(1:l, l + 1:n) = eye(l);
  tt = kappa / mu;
  A(l + 1, 1) = -tt; A(l + 1, 2) = tt; A(n, l - 1) = tt; A(n, l) = -tt;
  for i = 2:l - 1
    A(l + i, i) = -2 * tt; A(l + i, i + 1) = tt; A(l + i, i - 1) = tt;
  end
  A(l + 1:n, l + 1:n) = -delta / mu * eye(l);
  B = zeros(n, 2); B(l + 1, 1) = 1 / mu; B(n, 2) = -1 / mu;
  cases{end + 1} = mk('4.3', 'Hench et al. 1995: coupled springs, dashpots, masses (l)', l, A, ...
                      B, eye(n), eye(2), []);
end

% ---- SLICOT's solutions ----
printf('{\n"source": "CAREX (SLICOT Working Note 1999-14, BB01AD) examples with X = care(A, B, Q, R) of the control package %s (SLICOT SB02OD), GNU Octave %s (benchmarks/peers/carex_reference.m)",\n', ...
       control_version(), OCTAVE_VERSION);
printf('"cases": [\n');
for k = 1:numel(cases)
  c = cases{k};
  printf('{"name": "%s", "note": "%s", "parameter": %s, "n": %d, "m": %d,\n', c.name, c.note, ...
         json_num(c.parameter), size(c.A, 1), size(c.B, 2));
  printf(' "A": %s,\n "B": %s,\n "Q": %s,\n "R": %s,\n', json_rows(c.A), json_rows(c.B), json_rows(c.Q), json_rows(c.R));
  if ~isempty(c.Xexact)
    printf(' "X_exact": %s,\n', json_rows(c.Xexact));
  end
  try
    X = care(c.A, c.B, c.Q, c.R);
    X = (X + X') / 2;
    G = c.B * (c.R \ c.B');
    stable = max(real(eig(c.A - G * X))) < 0;
    printf(' "X": %s,\n "residual": %s, "stabilizing": %s}', json_rows(X), ...
           json_num(residual(c.A, c.B, c.Q, c.R, X)), merge(stable, 'true', 'false'));
  catch err
    printf(' "error": "%s"}', strrep(strtrim(err.message), '"', ''''));
  end
  if k < numel(cases)
    printf(',\n');
  else
    printf('\n');
  end
end
printf(']\n}\n');
