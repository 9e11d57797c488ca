"""Multi-object, multi-hand campaigns: the data behind the success predictor (thesis 5.5).

One :func:`~graspq_core.execution.campaign.run_campaign` per object and hand, each with its own
bag and try table under ``out/runs/<object>__<hand>/``, then one merged dataset
``out/tries.csv``. Resumable: finished clusters are skipped when the command is run again.
"""

import os
import time

from graspq_core.constants import METRIC_NAMES
from graspq_core.errors import InputError


def run_campaigns(objects, hands, out, per_object=8, orientations=2, variants=('light', 'heavy'),
                  generate=200, selection='stratified', rule=None, seed=0, jobs=None,
                  record_stream=False, mass=None, density=None, progress=True, engine=None,
                  sampler='table'):
    """Execute candidates of every object with every hand; returns a summary dict.

    Parameters
    ----------
    objects : list of str, built-in ids or mesh paths (paths need ``mass`` or ``density``)
    hands : list of str
    out : str, output folder
    per_object : int, candidates executed per object and hand
    orientations : int, stable poses (gravity vectors) per candidate
    variants : tuple of 'light' / 'heavy' (ignored for meshes given a mass or density)
    engine : EngineChoice, 'local', 'ray' or None (local); :func:`graspq_core.engine.make_engine`
    """
    from graspq_core.datasets_io import read_tries_csv, write_tries_csv
    from graspq_core.execution.campaign import CampaignSpec, run_campaign
    from graspq_core.execution.clusters import StopRule
    if not objects or not hands:
        raise InputError('give at least one object and one hand')
    start = time.perf_counter()
    runs, rows = [], []
    for object_id in objects:
        spec = {'name': object_id}
        if os.path.sep in object_id or os.path.isfile(object_id):
            if mass is None and density is None:
                raise InputError(f'{object_id}: a mesh path needs --mass or --density')
            spec.update({k: v for k, v in (('mass', mass), ('density', density)) if v})
        for hand in hands:
            name = f'{os.path.splitext(os.path.basename(object_id))[0]}__{hand}'
            run_dir = os.path.join(out, 'runs', name)
            summary = run_campaign(CampaignSpec(
                object_spec=spec, hand=hand, top=per_object, generate=generate, sampler=sampler,
                selection=selection, orientations=orientations, variants=tuple(variants),
                rule=rule or StopRule(), seed=seed, bag=os.path.join(run_dir, 'bag'),
                out_dir=run_dir, jobs=jobs, engine=engine, record_stream=record_stream),
                progress=progress)
            runs.append({'object': object_id, 'hand': hand, **{
                k: summary[k] for k in ('tries', 'scores', 'cluster_labels', 'dropped',
                                        'elapsed_s', 'engine')}})
            if os.path.isfile(summary['table']):
                rows.extend(read_tries_csv(summary['table']))
    table = os.path.join(out, 'tries.csv')
    write_tries_csv(rows, table)
    scores: dict[str, int] = {}
    for r in rows:
        scores[r['score']] = scores.get(r['score'], 0) + 1
    return {'objects': list(objects), 'hands': list(hands), 'tries': len(rows),
            'scores': scores, 'table': os.path.abspath(table), 'runs': runs,
            'elapsed_s': time.perf_counter() - start}


def enrich_tries(out, sampler_objects=None):
    """Fill the ``cand_*`` force-closure and closure-feature columns of a campaign's merged
    ``tries.csv`` from its runs' candidate tables (``runs/<object>__<hand>/candidates*.csv``),
    for campaigns run before those columns were recorded; writes ``tries.csv`` in place.

    Parameters
    ----------
    out : str, the campaign folder (``graspq campaign --out``)
    sampler_objects : dict object id -> ObjectModel or None (built-ins are loaded by id)

    Returns
    -------
    dict: table (path), tries, filled (tries whose candidate was found)
    """
    import glob

    from graspq_core.datasets_io import read_tries_csv, write_tries_csv
    from graspq_core.execution.campaign import candidates_from_table
    from graspq_core.hands import load_hand
    from graspq_core.objects import load_object
    table = os.path.join(out, 'tries.csv')
    rows = read_tries_csv(table)
    found = {}
    for run_dir in sorted(glob.glob(os.path.join(out, 'runs', '*__*'))):
        object_id, hand_name = os.path.basename(run_dir).rsplit('__', 1)
        obj = (sampler_objects or {}).get(object_id) or load_object(object_id)
        hand = load_hand(hand_name)
        for path in sorted(glob.glob(os.path.join(run_dir, 'candidates*.csv'))):
            for cand, metrics, _ in candidates_from_table(path, hand, obj):
                key = (object_id, hand.name, cand.id, getattr(cand, 'orientation_id', 0))
                found[key] = metrics
    filled = 0
    for row in rows:
        metrics = found.get((row['object_id'], row['hand'], row['candidate_id'],
                             int(row['orientation_id'])))
        if metrics is None:
            continue
        for name, value in metrics.items():
            if name not in METRIC_NAMES:
                row[f'cand_{name}'] = float(value)
        filled += 1
    write_tries_csv(rows, table)
    return {'table': os.path.abspath(table), 'tries': len(rows), 'filled': filled}
