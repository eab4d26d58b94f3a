# A sweep spec for python -m iapf.sweep (docs/python.md, "Sweeps on Dask"): the diamond under a
# lossy radio, the velocity damping on a grid and the radio delay sampled, A4 against robust,
# 5 seeds of the radio's and the sensing's draws: 3 x 20 x 2 x 5 = 600 runs.
#   .venv/bin/python -m iapf.sweep examples/sweep.yaml --progress
scenario: ../scenarios/diamond.yaml
algorithms: [A4, robust]
seeds: {count: 5, start: 0}
seed_keys: [communication.seed, sensing.seed]
set: {time.duration: 120, communication.loss: 0.1}
grid:
  controller.velocity_damping: [0.5, 1.0, 2.0]
sample:
  count: 20
  seed: 7
  keys:
    communication.delay: {uniform: [0.0, 0.3]}
trajectories: false
threads: 1
out: ../runs/sweep_example
plot: [{metric: min_separation.distance, parameter: controller.velocity_damping}]
