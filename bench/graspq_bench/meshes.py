"""``graspq bench meshes``: ``graspq bench closure --faces 320,5000,80000 --scan`` under a name of
its own, so that ``make bench`` runs it (closure cost against mesh detail, issue 16)."""

from graspq_bench import closure


def add_arguments(p):
    closure.add_arguments(p)
    p.set_defaults(faces='320,5000,80000', scan=True)


def run(args):
    return closure.run_faces(args)
