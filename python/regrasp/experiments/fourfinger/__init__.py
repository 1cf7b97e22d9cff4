"""The four-finger regrasp of "Regrasping Control by Multi-fingered Robot Hand": a 13-joint
hand lifts a PVC pipe and hands its grasp from one finger to another, instantaneously or
by shifting the grasping force linearly (``regrasp run fourfinger``)."""
