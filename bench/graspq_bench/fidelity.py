"""``graspq bench fidelity``: how credible the simulated ground truth is (writes docs/fidelity.md).

Per hand, over the built-in objects:

1. **Closures** (the static closure, ``--candidates`` per object): the share of candidates that
   reach closing (not in collision) with contact, the share of those in force closure, contacts
   by link kind, and the metric distributions next to the thesis's Table 4.3.
2. **Noise-free execution** of ``--execute`` random feasible candidates per object (light
   variant, most probable resting pose, no tracking or arm noise, one try each): the static
   closure against the executed grasp (Spearman correlation per metric, force-closure agreement),
   and the success of the candidates in force closure with QC1 above the median.
3. **Noisy execution** of the same candidates, ``--tries`` tries each under the default noise:
   success rate, failure reasons, Robust / Fragile / Futile shares (first three valid tries, the
   thesis's rule, and all tries), and the **noise ceiling**: the best accuracy any predictor can
   reach on single tries, mean over candidates of max(p, 1 - p), p its success rate.
4. **Convergence**: the noise-free tries again with half the time step and twice the solver
   iterations; the share of outcomes that stay the same.

Every run is a campaign (:func:`graspq_core.execution.campaign.run_campaign`) in its own folder
under ``--workdir``; runs go in parallel on all cores, each on one.
"""

import json
import os
import sys
import tempfile
import time

import numpy as np
import pandas as pd


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('campaigns of closures and noise-free / noisy tries on every built-in '
                 'object, on all cores'),
    'leaves_out': ('the success predictor')}

NOISE_FREE = {'tracking': {'position_std': 0.0, 'orientation_std': 0.0},
              'arm': {'noise_position': 0.0, 'noise_orientation': 0.0}}
THESIS = 'thesis Table 4.3'


def add_arguments(p):
    p.add_argument('--objects', default='all', help="comma-separated built-in ids or 'all'")
    p.add_argument('--hands', default='barrett,sdh', help='hands executed')
    p.add_argument('--closure-hands', default='barrett,sdh,sah',
                   help='hands whose closures are counted')
    p.add_argument('--candidates', type=int, default=100, help='closures per object and hand')
    p.add_argument('--execute', type=int, default=5, help='candidates executed per object')
    p.add_argument('--tries', type=int, default=10, help='noisy tries per candidate')
    p.add_argument('--jobs', type=int, default=None, help='parallel runs (default: all cores)')
    p.add_argument('--workdir', help='folder of the runs (default: a temporary one)')
    p.add_argument('--out', default=None, help='markdown file to write (default docs/fidelity.md)')
    p.add_argument('--no-convergence', action='store_true', help='skip the convergence check')


def _objects(text):
    from graspq_core.objects import list_objects
    if text == 'all':
        return [o['id'] if isinstance(o, dict) else getattr(o, 'id', o) for o in list_objects()]
    return [t.strip() for t in text.split(',') if t.strip()]


# --------------------------------------------------------------------------- the runs (workers)

def _closures(task):
    from graspq_core.candidate_table import generate_table
    summary = generate_table({'name': task['object']}, task['hand'], task['dir'],
                             max_candidates=task['candidates'], seed=task['seed'], jobs=1,
                             progress=False)
    return task, summary


def _execution(task):
    from graspq_core.execution.campaign import CampaignSpec, run_campaign
    from graspq_core.execution.clusters import StopRule
    rule = StopRule(task['tries'], task['tries'], max_attempts=3 * task['tries'])
    spec = CampaignSpec(object_spec={'name': task['object']}, hand=task['hand'],
                        top=task['execute'], candidates_path=task['candidates_path'],
                        selection='random', orientations=1, variants=('light',), rule=rule,
                        seed=task['seed'], out_dir=task['dir'], jobs=1, config=task['config'],
                        record_stream=False)
    return task, run_campaign(spec, progress=False)


def _run_all(fn, tasks, jobs, desc):
    from graspq_core.engine import LocalEngine, progress
    out = []
    with LocalEngine(jobs) as engine, progress(len(tasks), desc, 'run') as bar:
        for _, result in engine.as_completed(fn, tasks):
            out.append(result)
            bar.update(1)
    return out


# --------------------------------------------------------------------------- tables

def _closure_table(runs):
    from graspq_core.constants import METRIC_NAMES
    rows, metrics, links = [], [], []
    for task, summary in runs:
        table = pd.read_csv(summary['path'])
        reaching = table[table['status'] != 'in_collision']
        ok = table[table['status'] == 'ok']
        rows.append({'hand': task['hand'], 'object': task['object'], 'candidates': len(table),
                     'reach_closing': len(reaching), 'with_contact': len(ok),
                     'force_closure': int(pd.to_numeric(ok['force_closure']).fillna(0).sum())})
        part = ok[list(METRIC_NAMES)].apply(pd.to_numeric, errors='coerce')
        part['hand'] = task['hand']
        metrics.append(part)
        for text in ok['contacts']:
            for c in json.loads(text):
                links.append({'hand': task['hand'], 'link': _link_kind(c['link'])})
    return pd.DataFrame(rows), pd.concat(metrics, ignore_index=True), pd.DataFrame(links)


def _link_kind(link):
    for kind in ('dist', 'med', 'prox', 'knuckle', 'base'):
        if kind in link:
            return kind
    return 'palm'


def _spearman(a, b):
    from scipy.stats import spearmanr
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3 or np.ptp(a[ok]) == 0 or np.ptp(b[ok]) == 0:
        return float('nan'), int(ok.sum())
    return float(spearmanr(a[ok], b[ok]).statistic), int(ok.sum())


def _hand_figures(hand, closures, metrics, links, nf, ny, names, qc1_median):
    from graspq_core.labels import label
    c = closures[closures['hand'] == hand]
    out = {'candidates': int(c['candidates'].sum()), 'reach_closing': int(c['reach_closing'].sum()),
           'with_contact': int(c['with_contact'].sum()),
           'force_closure': int(c['force_closure'].sum())}
    out['contact_share'] = out['with_contact'] / max(out['reach_closing'], 1)
    out['force_closure_share'] = out['force_closure'] / max(out['with_contact'], 1)
    lk = links[links['hand'] == hand]['link'].value_counts() if len(links) else pd.Series()
    out['contacts_by_link'] = {k: int(v) for k, v in lk.items()}
    m = metrics[metrics['hand'] == hand]
    out['metric_stats'] = {n: _stats(m[n]) for n in names}
    if nf is None or not len(nf):
        return out
    f = nf[(nf['hand'] == hand) & nf['score'].isin(['SUCCESS', 'FAIL'])]
    f = f.sort_values('try_index').drop_duplicates('cluster_id')
    out['noise_free_tries'] = len(f)
    out['spearman'] = {n: _spearman(f[f'cand_{n}'].to_numpy(float), f[n].to_numpy(float))[0]
                       for n in names}
    static_fc = f['cand_QC1'].to_numpy(float) > 0
    exec_fc = f['force_closure'].astype(str).str.lower().isin(['true', '1']).to_numpy()
    out['force_closure_agreement'] = float(np.mean(static_fc == exec_fc)) if len(f) else np.nan
    good = f[(f['cand_QC1'] > qc1_median) & static_fc]
    out['fc_above_median_success'] = (float((good['score'] == 'SUCCESS').mean())
                                      if len(good) else float('nan'))
    out['fc_above_median_n'] = len(good)
    out['noise_free_success'] = float((f['score'] == 'SUCCESS').mean()) if len(f) else np.nan
    n = ny[ny['hand'] == hand]
    scored = n[n['score'].isin(['SUCCESS', 'FAIL'])]
    out['noisy_tries'] = len(n)
    out['noisy_success'] = float((scored['score'] == 'SUCCESS').mean()) if len(scored) else np.nan
    out['reasons'] = {k: int(v) for k, v in n['reason'].value_counts().items()}
    rates, three, alls = [], [], []
    for _, g in scored.sort_values('try_index').groupby('cluster_id'):
        scores = g['score'].tolist()
        alls.append(label(scores))
        three.append(label(scores[:3]))
        if len(scores) >= 10:
            rates.append(float(np.mean([s == 'SUCCESS' for s in scores])))
    out['rff_first_three'] = _shares(three)
    out['rff_all_tries'] = _shares(alls)
    out['noise_ceiling'] = (float(np.mean([max(p, 1 - p) for p in rates])) if rates
                            else float('nan'))
    out['noise_ceiling_candidates'] = len(rates)
    return out


def _stats(x):
    x = pd.to_numeric(x, errors='coerce').to_numpy(float)
    x = x[np.isfinite(x)]
    if not len(x):
        return {}
    p10, med, p90 = np.percentile(x, [10, 50, 90])
    return {'min': float(x.min()), 'p10': float(p10), 'median': float(med), 'p90': float(p90),
            'max': float(x.max())}


def _shares(labels):
    labels = [v for v in labels if v]
    return {k: (labels.count(k) / len(labels) if labels else float('nan'))
            for k in ('ROBUST', 'FRAGILE', 'FUTILE')}


def _convergence(nf, fine):
    if nf is None or fine is None or not len(nf) or not len(fine):
        return {}
    a = nf.sort_values('try_index').drop_duplicates('cluster_id').set_index('cluster_id')['score']
    b = fine.sort_values('try_index').drop_duplicates('cluster_id').set_index('cluster_id')[
        'score']
    common = a.index.intersection(b.index)
    same = float((a[common] == b[common]).mean()) if len(common) else float('nan')
    return {'tries': int(len(common)), 'same_outcome': same,
            'success_default': float((a[common] == 'SUCCESS').mean()) if len(common) else np.nan,
            'success_fine': float((b[common] == 'SUCCESS').mean()) if len(common) else np.nan}


# --------------------------------------------------------------------------- the report

def _write(doc, path):
    from graspq_core.analysis.variability import THESIS_TABLE_4_3
    cfg = doc['settings']
    md = ['# Fidelity of the simulated ground truth', '',
          f"`graspq bench fidelity` ({doc['date']}, {doc['elapsed_s'] / 60:.0f} min on "
          f"{doc['cpus']} cores): {len(cfg['objects'])} built-in objects, {cfg['candidates']} "
          f"closures per object and hand; {cfg['execute']} executed candidates per object and "
          f"hand (light, most probable resting pose), {cfg['tries']} noisy tries each.", '',
          '## Closures and executed tries per hand', '',
          '| hand | with contact | in force closure | noise-free success | success, FC and QC1 > '
          'median | noisy success | noise ceiling | Robust / Fragile / Futile (3 tries) |',
          '| --- | --- | --- | --- | --- | --- | --- | --- |']
    for hand, f in doc['hands'].items():
        rff = f.get('rff_first_three', {})
        md.append(f"| {hand} | {100 * f['contact_share']:.0f} % ({f['with_contact']}/"
                  f"{f['reach_closing']}) | {100 * f['force_closure_share']:.0f} % | "
                  + (f"{_pct(f.get('noise_free_success'))} | "
                     f"{_pct(f.get('fc_above_median_success'))} ({f.get('fc_above_median_n')}) | "
                     f"{_pct(f.get('noisy_success'))} | {_num(f.get('noise_ceiling'))} | "
                     + ' / '.join(_pct(rff.get(k)) for k in ('ROBUST', 'FRAGILE', 'FUTILE'))
                     + ' |' if 'noisy_success' in f else '- | - | - | - | - |'))
    md += ['', 'Targets (issue "Simulated grasps that behave like real ones"): with contact >= '
           '80 %, force closure >= 40 % (Barrett, SDH), success of FC grasps with QC1 above the '
           'median >= 90 % noise-free.', '']
    md += ['## Static closure vs noise-free execution', '',
           '| hand | tries | FC agreement | ' + ' | '.join(doc['metrics']) + ' |',
           '| --- | --- | --- | ' + ' | '.join('---' for _ in doc['metrics']) + ' |']
    for hand, f in doc['hands'].items():
        if 'spearman' in f:
            md.append(f"| {hand} | {f['noise_free_tries']} | "
                      f"{_pct(f['force_closure_agreement'])} | "
                      + ' | '.join(_num(f['spearman'][m]) for m in doc['metrics']) + ' |')
    md += ['', 'Spearman correlation of each metric between the static closure and the executed '
           'grasp (target >= 0.9), force-closure agreement (target >= 90 %).', '']
    md += ['## Failure reasons of the noisy tries', '']
    for hand, f in doc['hands'].items():
        if 'reasons' in f:
            md.append(f"- {hand}: " + ', '.join(f'{k} {v}' for k, v in f['reasons'].items()))
    md += ['', '## Candidates not executed (per hand, summed over objects)', '']
    for hand in doc['settings']['hands']:
        total = {}
        for key, dropped in doc['dropped'].items():
            if key.split('/')[0] == hand:
                for reason, n in dropped.items():
                    total[reason] = total.get(reason, 0) + n
        md.append(f"- {hand}: " + (', '.join(f'{k} {v}' for k, v in sorted(total.items()))
                                  or 'none'))
    md += ['', '## Contacts by link', '']
    for hand, f in doc['hands'].items():
        md.append(f"- {hand}: " + ', '.join(f'{k} {v}' for k, v in f['contacts_by_link'].items()))
    md += ['', '## Metric distributions of the closures with contact (min / P10 / median / P90 / '
           'max)', '', '| metric | ' + ' | '.join(list(doc['hands']) + [THESIS]) + ' |',
           '| --- | ' + ' | '.join('---' for _ in range(len(doc['hands']) + 1)) + ' |']
    for m in doc['metrics']:
        cells = []
        for f in doc['hands'].values():
            s = f['metric_stats'].get(m, {})
            cells.append(' / '.join(_num(s.get(k)) for k in ('min', 'p10', 'median', 'p90', 'max'))
                         if s else '-')
        t = THESIS_TABLE_4_3.loc[m]
        cells.append(' / '.join(_num(t[k]) for k in ('min', 'p10', 'median', 'p90', 'max')))
        md.append(f'| {m} | ' + ' | '.join(cells) + ' |')
    conv = doc.get('convergence') or {}
    if conv:
        md += ['', '## Convergence', '',
               f"{conv['tries']} noise-free tries again at half the time step and twice the solver "
               f"iterations: {_pct(conv['same_outcome'])} keep their outcome (success "
               f"{_pct(conv['success_default'])} -> {_pct(conv['success_fine'])}).", '']
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, 'w') as f:
        f.write('\n'.join(md) + '\n')


def _pct(v):
    return '-' if v is None or not np.isfinite(v) else f'{100 * v:.0f} %'


def _num(v):
    return '-' if v is None or not np.isfinite(v) else f'{v:.3g}'


def run(args):
    from graspq_core.analysis.variability import THESIS_TABLE_4_3
    from graspq_core.constants import METRIC_NAMES
    from graspq_core.simulation.config import load_config
    start = time.perf_counter()
    objects = _objects(args.objects)
    hands = [h.strip() for h in args.hands.split(',') if h.strip()]
    closure_hands = sorted(set(hands) | {h.strip() for h in args.closure_hands.split(',')
                                         if h.strip()})
    work = args.workdir or tempfile.mkdtemp(prefix='graspq_fidelity_')
    seed = 0
    tasks = [{'object': o, 'hand': h, 'candidates': args.candidates, 'seed': seed,
              'dir': os.path.join(work, 'closures', h, o)} for h in closure_hands for o in objects]
    closure_runs = _run_all(_closures, tasks, args.jobs, 'closures')
    paths = {(t['hand'], t['object']): s['path'] for t, s in closure_runs}
    base = {'execute': args.execute, 'seed': seed}
    phases = {'noise_free': (NOISE_FREE, 1)}
    if args.tries > 0:
        phases['noisy'] = (None, args.tries)
    if not args.no_convergence:
        cfg = load_config()
        fine = {'physics': {'timestep': float(cfg.physics.timestep) / 2,
                            'solver_iterations': 2 * int(cfg.physics.solver_iterations)}}
        phases['fine'] = ({**NOISE_FREE, **fine}, 1)
    results = {}
    for phase, (config, tries) in phases.items():
        tasks = [{**base, 'object': o, 'hand': h, 'candidates_path': paths[(h, o)],
                  'config': config, 'tries': tries,
                  'dir': os.path.join(work, phase, h, o)} for h in hands for o in objects]
        results[phase] = _run_all(_execution, tasks, args.jobs, phase.replace('_', '-'))
    closures, metrics, links = _closure_table(closure_runs)
    tables = {}
    for phase, runs in results.items():
        frames = [pd.read_csv(s['table']) for _, s in runs
                  if os.path.isfile(s['table']) and s['tries']]
        tables[phase] = pd.concat(frames, ignore_index=True) if frames else None
    qc1_median = float(THESIS_TABLE_4_3.loc['QC1', 'median'])
    doc = {'bench': 'fidelity', 'date': time.strftime('%Y-%m-%d'), 'cpus': os.cpu_count(),
           'settings': {'objects': objects, 'hands': hands, 'candidates': args.candidates,
                        'execute': args.execute, 'tries': args.tries},
           'metrics': list(METRIC_NAMES), 'qc1_median_thesis': qc1_median,
           'hands': {h: _hand_figures(h, closures, metrics, links,
                                      tables.get('noise_free') if h in hands else None,
                                      tables.get('noisy', pd.DataFrame(columns=['hand'])),
                                      METRIC_NAMES, qc1_median)
                     for h in closure_hands},
           'dropped': {f'{t["hand"]}/{t["object"]}': s['dropped']
                       for t, s in results.get('noisy', results['noise_free'])},
           'convergence': _convergence(tables.get('noise_free'), tables.get('fine')),
           'workdir': work}
    doc['elapsed_s'] = time.perf_counter() - start
    out = args.out or os.path.join(_repo_root(), 'docs', 'fidelity.md')
    _write(doc, out)
    doc['report'] = out
    if args.json:
        print(json.dumps(doc, default=float))
    else:
        print(f'fidelity report: {out} ({doc["elapsed_s"] / 60:.1f} min; runs in {work})',
              file=sys.stderr)
    return 0


def _repo_root():
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
