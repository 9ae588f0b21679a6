# A RockLab bench case (granular-dense-N, granular-flow-N) in YADE: FrictMat spheres with
# FrictPhys and the Cundall-Strack law (linear normal and shear springs, Coulomb slip), the same
# particles (the .spheres file `rocklab bench --export-peers` writes), stiffnesses, friction, six
# walls, gravity, time step and Verlet distance. FrictPhys has no dashpot: this deck is undamped
# (RockLab's case has a light normal dashpot, beta = 0.05). Run by run_peers.py as
#   yade -j1 -n -x yade_granular.py CASE.json
# and prints the CPU time of the timed steps and the contact network at the end.
import json, math, resource, sys

cfg = json.load(open(sys.argv[-1]))
r_mean = cfg["mean_radius"]
# FrictPhys: kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) = E r for two equal spheres, ks = poisson kn.
young = cfg["kn"] / r_mean
grain = O.materials.append(FrictMat(young=young, poisson=cfg["kt"] / cfg["kn"],
                                    frictionAngle=math.atan(cfg["mu"]), density=cfg["density"]))
for line in open(cfg["spheres"]):
    x, y, z, r = map(float, line.split())
    O.bodies.append(sphere((x, y, z), r, material=grain))
n = len(O.bodies)
w = cfg["walls"]
for axis, lo, hi in ((0, w["xlo"], w["xhi"]), (1, w["ylo"], w["yhi"]), (2, w["zlo"], w["zhi"])):
    p = [0.0, 0.0, 0.0]
    p[axis] = lo
    O.bodies.append(wall(tuple(p), axis, sense=1, material=grain))
    p[axis] = hi
    O.bodies.append(wall(tuple(p), axis, sense=-1, material=grain))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], verletDist=cfg["skin"]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(gravity=(0, 0, -cfg["g"]), damping=0.0),
]
O.dt = cfg["dt"]
O.run(cfg["warmup_steps"], True)
t0 = resource.getrusage(resource.RUSAGE_SELF)
O.run(cfg["steps"], True)
t1 = resource.getrusage(resource.RUSAGE_SELF)
cpu = (t1.ru_utime - t0.ru_utime) + (t1.ru_stime - t0.ru_stime)
pairs = walls = 0
for i in O.interactions:
    if not i.isReal or i.geom.penetrationDepth <= 0:
        continue
    if i.id1 >= n or i.id2 >= n:
        walls += 1
    else:
        pairs += 1
print("PEER_CPU %.6f" % cpu)
print("PEER_CONTACTS pairs %d walls %d atoms %d" % (pairs, walls, n))
