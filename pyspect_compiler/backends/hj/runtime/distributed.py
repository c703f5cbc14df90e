"""Several processes, one program: jax.distributed from the standard environment.

A run is multi-process when its environment says so, in one of the ways
JAX itself knows:

- JAX_COORDINATOR_ADDRESS (host:port of process 0), JAX_NUM_PROCESSES and
  JAX_PROCESS_ID, set by hand or by a launcher (JAX reads the first itself);
- a SLURM job step of several tasks (`srun`), or an Open MPI job of several
  ranks, which jax.distributed.initialize() reads on its own.

Then jax.distributed.initialize() is called once, before JAX touches a
device, and jax.devices() lists every process's devices; each process runs
the same program on its share of the grid. Process 0 alone prints and saves
(`is_lead`). On CPU the processes exchange halos through gloo.
"""

from __future__ import annotations

import os

import jax

_initialized = False


def launch_arguments() -> dict | None:
    """initialize()'s arguments for this environment, or None for a single process."""
    env = os.environ
    if env.get("JAX_COORDINATOR_ADDRESS") and env.get("JAX_NUM_PROCESSES"):
        if int(env["JAX_NUM_PROCESSES"]) < 2:
            return None
        return {"coordinator_address": env["JAX_COORDINATOR_ADDRESS"],
                "num_processes": int(env["JAX_NUM_PROCESSES"]),
                "process_id": int(env.get("JAX_PROCESS_ID", "0"))}
    slurm_step = all(k in env for k in ("SLURM_JOB_ID", "SLURM_STEP_NODELIST", "SLURM_PROCID",
                                        "SLURM_LOCALID"))
    if slurm_step and int(env.get("SLURM_NTASKS", "1")) > 1:
        return {}  # JAX detects the coordinator, count and id from SLURM
    if "OMPI_MCA_orte_hnp_uri" in env and int(env.get("OMPI_COMM_WORLD_SIZE", "1")) > 1:
        return {}
    return None


def initialize_from_environment() -> bool:
    """Join the other processes if the environment names them (once); True if several."""
    global _initialized
    if not _initialized:
        arguments = launch_arguments()
        if arguments is not None:
            if jax.config.jax_cpu_collectives_implementation is None:
                # CPU processes exchange halos through gloo (older JAX has none by default)
                jax.config.update("jax_cpu_collectives_implementation", "gloo")
            jax.distributed.initialize(**arguments)
        _initialized = True
    return jax.process_count() > 1


def global_devices() -> list:
    """Every device of every process (after joining them, if the environment says to)."""
    initialize_from_environment()
    return jax.devices()


def is_lead() -> bool:
    """True in the process that prints and saves: process 0, or the only one."""
    initialize_from_environment()
    return jax.process_index() == 0


def to_host(outputs: dict) -> dict:
    """The program's outputs as host arrays, whole, in every process.

    Under jax.distributed no process holds a whole array, so the parts are
    gathered from all processes first.
    """
    leaves = jax.tree_util.tree_leaves(outputs)
    if all(getattr(a, "is_fully_addressable", True) for a in leaves):
        return jax.device_get(outputs)
    from jax.experimental import multihost_utils

    return multihost_utils.process_allgather(outputs, tiled=True)
