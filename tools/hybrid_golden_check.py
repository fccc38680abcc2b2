#!/usr/bin/env python3
"""Compare candidate trajectories with hybrid-domain golden trajectories.

Format: docs/hybrid-domains.md section 5 (JSON Lines, one episode per
line). The candidate is what a reimplementation wrote after replaying each
golden episode (same reset draws or initial state, same actions and
parameters, same per-step draws). Episodes are paired by line order; if both
files carry `env` and `seed`, those must agree too.

Compared, per episode:
  obs0                       numerically (required)
  steps                      same number of steps (required)
Per step:
  action                     exact integer (required)
  obs                        numerically (required)
  reward                     numerically (required)
  terminated, truncated      exact booleans (required)
  params, state, goal_params numerically, when present in both files
  frames, goal_action        exact integers, when present in both files
`--require FIELD,...` makes optional fields mandatory in the candidate.

Two numbers a (candidate) and b (golden) match when
  |a - b| <= tol   or   |a - b| <= tol * |b|        (default tol = 1e-9)
Booleans never match numbers; None (JSON null) matches only None; lists
must have equal lengths; dicts must have the same keys.

Usage:
  hybrid_golden_check.py CANDIDATE.jsonl GOLDEN.jsonl [CAND2 GOLD2 ...] [--tol T]
  hybrid_golden_check.py CANDIDATE_DIR GOLDEN_DIR [--tol T]   (pairs *.jsonl by file name)

Prints "<golden file>: N/M episodes match" per file (plus the first mismatch)
and exits 0 only if every episode of every file matches; 1 on any mismatch;
2 on usage or input errors. Standard library only.
"""
import argparse
import json
import math
import os
import sys

REQUIRED_STEP = ('action', 'obs', 'reward', 'terminated', 'truncated')
OPTIONAL_NUMERIC = ('params', 'state', 'goal_params')
OPTIONAL_EXACT = ('frames', 'goal_action')


class Mismatch(Exception):
    pass


def load_jsonl(path):
    out = []
    with open(path, 'r', encoding='utf-8') as fh:
        for lineno, line in enumerate(fh, 1):
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError as exc:
                raise ValueError('%s line %d: invalid JSON: %s' % (path, lineno, exc))
    return out


def is_num(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def num_close(a, b, tol):
    a, b = float(a), float(b)
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    d = abs(a - b)
    return d <= tol or d <= tol * abs(b)


def compare(cand, gold, tol, where):
    """Recursive numeric comparison; raises Mismatch with a path."""
    if isinstance(gold, bool) or isinstance(cand, bool):
        if not (isinstance(gold, bool) and isinstance(cand, bool) and gold == cand):
            raise Mismatch('%s: expected %s got %s' % (where, json.dumps(gold), json.dumps(cand)))
        return
    if gold is None or cand is None:
        if not (gold is None and cand is None):
            raise Mismatch('%s: expected %s got %s' % (where, json.dumps(gold), json.dumps(cand)))
        return
    if is_num(gold):
        if not is_num(cand):
            raise Mismatch('%s: expected number %r got %s' % (where, gold, json.dumps(cand)))
        if not num_close(cand, gold, tol):
            raise Mismatch('%s: expected %r got %r (diff %.3g)' % (where, gold, cand,
                                                                  abs(float(cand) - float(gold))))
        return
    if isinstance(gold, list):
        if not isinstance(cand, list) or len(cand) != len(gold):
            raise Mismatch('%s: expected a list of %d got %s' % (
                where, len(gold), ('a list of %d' % len(cand)) if isinstance(cand, list) else json.dumps(cand)))
        for i, (c, g) in enumerate(zip(cand, gold)):
            compare(c, g, tol, '%s[%d]' % (where, i))
        return
    if isinstance(gold, dict):
        if not isinstance(cand, dict) or set(cand) != set(gold):
            raise Mismatch('%s: expected keys %s got %s' % (
                where, sorted(gold), sorted(cand) if isinstance(cand, dict) else json.dumps(cand)))
        for k in sorted(gold):
            compare(cand[k], gold[k], tol, '%s.%s' % (where, k))
        return
    if cand != gold:
        raise Mismatch('%s: expected %s got %s' % (where, json.dumps(gold), json.dumps(cand)))


def exact_int(cand, gold, where):
    if isinstance(cand, bool) or isinstance(gold, bool) or not isinstance(cand, int) \
            or not isinstance(gold, int) or cand != gold:
        # accept 3.0 for 3 from languages that write integral floats
        if is_num(cand) and is_num(gold) and float(cand) == float(gold) and float(gold).is_integer():
            return
        raise Mismatch('%s: expected %s got %s' % (where, json.dumps(gold), json.dumps(cand)))


def check_episode(cand, gold, tol, require):
    for key in ('env', 'seed'):
        if key in cand and key in gold and cand[key] != gold[key]:
            raise Mismatch('%s: expected %s got %s (episodes out of order?)' % (
                key, json.dumps(gold[key]), json.dumps(cand[key])))
    if 'obs0' not in cand:
        raise Mismatch('obs0: missing in candidate')
    compare(cand['obs0'], gold['obs0'], tol, 'obs0')
    cs, gs = cand.get('steps'), gold['steps']
    if not isinstance(cs, list):
        raise Mismatch('steps: missing in candidate')
    for t, (c, g) in enumerate(zip(cs, gs)):
        w = 'step %d ' % t
        for key in REQUIRED_STEP + tuple(require):
            if key not in c:
                raise Mismatch(w + key + ': missing in candidate')
        exact_int(c['action'], g['action'], w + 'action')
        compare(c['obs'], g['obs'], tol, w + 'obs')
        compare(c['reward'], g['reward'], tol, w + 'reward')
        for key in ('terminated', 'truncated'):
            if not isinstance(c[key], bool) or c[key] != g[key]:
                raise Mismatch('%s%s: expected %s got %s' % (w, key, json.dumps(g[key]), json.dumps(c[key])))
        for key in OPTIONAL_NUMERIC:
            if key in c and key in g:
                compare(c[key], g[key], tol, w + key)
        for key in OPTIONAL_EXACT:
            if key in c and key in g:
                exact_int(c[key], g[key], w + key)
    if len(cs) != len(gs):
        raise Mismatch('episode length: expected %d steps got %d' % (len(gs), len(cs)))


def check_file(cand_path, gold_path, tol, require):
    gold = load_jsonl(gold_path)
    cand = load_jsonl(cand_path)
    n_ok, first = 0, None
    for i, g in enumerate(gold):
        if i >= len(cand):
            msg = 'episode %d: missing in candidate' % i
        else:
            try:
                check_episode(cand[i], g, tol, require)
                n_ok += 1
                continue
            except Mismatch as exc:
                msg = 'episode %d (env %s, seed %s): %s' % (i, g.get('env'), g.get('seed'), exc)
        if first is None:
            first = msg
    extra = len(cand) - len(gold)
    if extra > 0 and first is None:
        first = 'candidate has %d extra episode(s)' % extra
    line = '%s: %d/%d episodes match' % (os.path.basename(gold_path), n_ok, len(gold))
    if first:
        line += '; first mismatch: ' + first
    print(line)
    return n_ok == len(gold) and extra <= 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('paths', nargs='+', help='CANDIDATE GOLDEN pairs, or CANDIDATE_DIR GOLDEN_DIR')
    ap.add_argument('--tol', type=float, default=1e-9, help='absolute-or-relative tolerance (default 1e-9)')
    ap.add_argument('--require', default='', help='comma-separated optional step fields to require')
    args = ap.parse_args(argv)
    require = [r for r in args.require.split(',') if r]
    pairs = []
    if len(args.paths) == 2 and os.path.isdir(args.paths[0]) and os.path.isdir(args.paths[1]):
        cdir, gdir = args.paths
        names = sorted(n for n in os.listdir(gdir) if n.endswith('.jsonl'))
        if not names:
            print('no *.jsonl files in %s' % gdir, file=sys.stderr)
            return 2
        for n in names:
            pairs.append((os.path.join(cdir, n), os.path.join(gdir, n)))
    elif len(args.paths) % 2 == 0:
        pairs = list(zip(args.paths[0::2], args.paths[1::2]))
    else:
        ap.print_usage(sys.stderr)
        print('need CANDIDATE GOLDEN pairs or two directories', file=sys.stderr)
        return 2
    ok = True
    for cpath, gpath in pairs:
        try:
            if not os.path.exists(cpath):
                print('%s: 0/%d episodes match; candidate file %s missing' % (
                    os.path.basename(gpath), len(load_jsonl(gpath)), cpath))
                ok = False
                continue
            ok = check_file(cpath, gpath, args.tol, require) and ok
        except (OSError, ValueError) as exc:
            print('error: %s' % exc, file=sys.stderr)
            return 2
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
