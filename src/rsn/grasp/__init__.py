"""Pose estimation and the reactive grasping rig (paper: "Pose Estimation", "Reactive Grasping").

Modules: :mod:`~rsn.grasp.perception.pose` (pile pose from a mask and a depth image),
:mod:`~rsn.grasp.control.forces` (sensor calibration, eq. 6, contact normal),
:mod:`~rsn.grasp.sim.instruments` and :mod:`~rsn.grasp.sim.piles` (the steel instruments and their
piles), :mod:`~rsn.grasp.sim.end_effector` (the pybullet end effector),
:mod:`~rsn.grasp.studies.paired_scene` (OLG and RG trials), :mod:`~rsn.grasp.analysis.traces` (the
force-trace file format); the experiment's numbers from the traces:
:mod:`~rsn.grasp.analysis.outcomes` (one row per trial), :mod:`~rsn.grasp.analysis.protocol_summary`
(one protocol), :mod:`~rsn.grasp.analysis.comparison` (RG against OLG on paired scenes),
:mod:`~rsn.stats`, :mod:`~rsn.grasp.analysis.sensing_errors` (the sensing bench),
:mod:`~rsn.grasp.figures.grasping`; one module per DVC stage holds its ``run``.
"""
