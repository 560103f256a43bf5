% Writes linalg_octave.json: GNU Octave's results for the cases of linalg_scipy.json (made by
% linalg_reference.py, whose inputs this reads): expm (Octave's own: trace shift, balancing and
% a [8/8] Padé approximant with scaling and squaring), c2d(ss(A, B, I, 0), T, 'zoh') (SLICOT
% MB05ND: e^{AT} and its integral, not Octave's expm) and [X, L, K] = dare(A, B, Q, R, N)
% (SLICOT SB02OD) of the control package. For the tests of
% smc::linalg's expm(), c2d() and dare(). Run once, after linalg_reference.py, with Debian's
% octave and octave-control:
%
%     cd tests/data && octave --no-gui --quiet linalg_reference_octave.m > linalg_octave.json
%
% The inputs are read exactly (str2double; jsondecode is off by an ulp on some decimals) and
% every number is written with 17 significant digits (it reads back as the same double).
% Never edit a number in the JSON to make a test pass.

1;

function s = json_num(v)
  s = sprintf('%.17g', v);
end

function s = json_rows(M)
  parts = cell(1, size(M, 1));
  for i = 1:size(M, 1)
    parts{i} = ['[' strjoin(arrayfun(@json_num, M(i, :), 'UniformOutput', false), ', ') ']'];
  end
  s = ['[' strjoin(parts, ', ') ']'];
end

function [s, pos] = refill(s, v, pos)
  % The numbers of s, in document order, replaced by v(pos:...) (row-major matrices).
  if isstruct(s)
    f = fieldnames(s);
    for e = 1:numel(s)
      for i = 1:numel(f)
        [s(e).(f{i}), pos] = refill(s(e).(f{i}), v, pos);
      end
    end
  elseif iscell(s)
    for e = 1:numel(s)
      [s{e}, pos] = refill(s{e}, v, pos);
    end
  elseif isnumeric(s)
    k = numel(s);
    if k > 0
      s = reshape(v(pos:pos + k - 1), size(s, 2), size(s, 1)).';
    end
    pos = pos + k;
  end
end

function d = read_exactly(file)
  % jsondecode reads some decimals one unit in the last place off; str2double reads them
  % exactly. Its numbers replace jsondecode's, matched in document order.
  text = fileread(file);
  d = jsondecode(text);
  numbers = regexp(regexprep(text, '"[^"]*"', '""'), '-?\d+(\.\d+)?([eE][+-]?\d+)?', 'match');
  [exact, pos] = refill(d, str2double(numbers), 1);
  assert(pos == numel(numbers) + 1);
  % The same numbers up to rounding: the match is in order.
  for family = {'expm', 'c2d', 'dare'}
    a = as_list(d.(family{1}));
    b = as_list(exact.(family{1}));
    for k = 1:numel(a)
      assert(max(abs(a{k}.A(:) - b{k}.A(:))) <= 1e-15 * max(abs(a{k}.A(:))));
    end
  end
  d = exact;
end

function c = as_list(s)
  % jsondecode gives a struct array when every case has the same fields, a cell otherwise.
  if iscell(s)
    c = s;
  else
    c = num2cell(s);
  end
end

pkg load control;
data = read_exactly('linalg_scipy.json');
v = ver('control');
printf('{\n"source": "expm, and c2d (zoh) and dare of the control package %s, of GNU Octave %s (tests/data/linalg_reference_octave.m)"', v.Version, version());

printf(',\n"expm": [\n');
cases = as_list(data.expm);
for k = 1:numel(cases)
  c = cases{k};
  if k > 1, printf(',\n'); end
  printf('{"name": "%s", "expA": %s}', c.name, json_rows(expm(c.A)));
end
printf('\n]');

printf(',\n"c2d": [\n');
cases = as_list(data.c2d);
for k = 1:numel(cases)
  c = cases{k};
  n = size(c.A, 1);
  m = size(c.B, 2);
  sysd = c2d(ss(c.A, c.B, eye(n), zeros(n, m)), c.T, 'zoh');
  [Phi, Gamma] = ssdata(sysd);
  if k > 1, printf(',\n'); end
  printf('{"name": "%s", "T": %s, "Phi": %s, "Gamma": %s}', c.name, json_num(c.T), json_rows(Phi), json_rows(Gamma));
end
printf('\n]');

printf(',\n"dare": [\n');
cases = as_list(data.dare);
for k = 1:numel(cases)
  c = cases{k};
  if isempty(c.N)
    [X, ~, K] = dare(c.A, c.B, c.Q, c.R);
  else
    [X, ~, K] = dare(c.A, c.B, c.Q, c.R, c.N);
  end
  if k > 1, printf(',\n'); end
  printf('{"name": "%s", "X": %s, "K": %s}', c.name, json_rows(X), json_rows(K));
end
printf('\n]\n}\n');
