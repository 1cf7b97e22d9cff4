"""Sensor models: the one model of each kind of sensor the strategies use, each with its
own rate, latency (an :class:`regrasp.rtloop.DelayLine`), quantisation and noise. They
read ground truth from a plant and hand out timestamped measurements; a controller sees
nothing else.

* :class:`regrasp.sensors.encoders.Encoder`: joint and motor encoders (angles and
  velocities), quantised, noisy, delayed.
* :class:`regrasp.sensors.pose_camera.PoseCamera`: cameras estimating an object's pose at
  their frame rate and latency, with a planar (image moments) or a spatial (6-D tracker
  with motion blur) estimator.
* :class:`regrasp.sensors.force.ForceSensor`: fingertip and pad force sensors,
  saturating, noisy, quantised, delayed.
"""
