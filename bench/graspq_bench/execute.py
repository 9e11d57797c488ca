"""``graspq bench execute``: simulated seconds per wall second of one try, tries per hour.

Target: at least 30x real time on one core. One process, one world; the centred
top-down power grasp of the Barrett hand on the light box, run through all ten steps.
"""

import json
import time


#: What the figures include and leave out (printed by ``graspq bench``, kept in
#: results.md).
SCOPE = {
    'includes': ('run_try of the lift protocol (ten steps, noise on) in one warm world, with '
                 'and without the recorded pose and joint streams; one warm-up try, reported '
                 'as setup_s'),
    'leaves_out': ('writing the bag and tries.csv (the graspq execute path adds them), world '
                   'creation and kinematics (setup_s)')}


def measure(seconds=10.0, hand='barrett', object_id='box', record_stream=True, seed=0, config=None):
    """Run tries for about ``seconds`` of wall time after one warm-up try.

    Returns
    -------
    dict: tries, sim_s (per try, mean), wall_s and cpu_s (per try, mean), sim_per_wall,
    sim_per_cpu (the one-core figure when other processes share the machine), tries_per_hour,
    steps_per_s, setup_s, scores; ``config``: overrides of the simulation config
    """
    import numpy as np

    from graspq_core.execution.arm import ArmKinematics
    from graspq_core.execution.handmade import top_down_candidate, upright_orientation
    from graspq_core.execution.protocol import run_try
    from graspq_core.simulation.world import World
    from graspq_core.objects import load_object

    t0 = time.perf_counter()
    obj = load_object(object_id, variant='light')
    world = World.create(obj, hand, config)
    kin = ArmKinematics(world.urdf_path, world.cfg.arm)
    orientation = upright_orientation(obj)
    cand = top_down_candidate(world, orientation)
    rng = np.random.default_rng(seed)
    run_try(world, kin, cand, orientation, rng, record_stream=record_stream)
    setup = time.perf_counter() - t0
    sims, walls, cpus, scores, steps = [], [], [], {}, 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds or not walls:
        before = world.steps
        t, c = time.perf_counter(), time.process_time()
        result = run_try(world, kin, cand, orientation, rng, len(walls),
                         record_stream=record_stream)
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
        sims.append(result.sim_time)
        steps += world.steps - before
        scores[result.record.score] = scores.get(result.record.score, 0) + 1
    wall, sim, cpu = float(np.mean(walls)), float(np.mean(sims)), float(np.mean(cpus))
    world.close()
    kin.close()
    return {'object': object_id, 'hand': hand, 'record_stream': record_stream,
            'tries': len(walls), 'sim_s': sim, 'wall_s': wall, 'sim_per_wall': sim / wall,
            'cpu_s': cpu, 'sim_per_cpu': sim / cpu,
            'tries_per_hour': 3600.0 / wall, 'steps_per_s': steps / float(np.sum(walls)),
            'setup_s': setup, 'scores': scores}


def run(args):
    seconds = args.seconds or 10.0
    config = json.loads(args.set) if args.set else None
    results = [measure(seconds / 2, record_stream=True, config=config),
               measure(seconds / 2, record_stream=False, config=config)]
    if args.json:
        print(json.dumps(results))
        return 0
    for r in results:
        stream = 'on' if r['record_stream'] else 'off'
        print(f'execute ({r["object"]}, {r["hand"]}, stream {stream}):'
              f' {r["tries"]} tries, {r["sim_s"]:.2f} s simulated in {r["wall_s"]:.3f} s each -> '
              f'{r["sim_per_wall"]:.1f} x real time ({r["sim_per_cpu"]:.1f} x per CPU second), '
              f'{r["tries_per_hour"]:.0f} tries/hour on one core ({r["steps_per_s"]:.0f} steps/s; '
              f'setup {r["setup_s"]:.1f} s; target >= 30 x)')
    return 0


def add_arguments(p):
    p.add_argument('--set', default=None,
                   help='JSON overrides of the simulation config, e.g. '
                        '{"physics": {"solver_iterations": 300}}')
