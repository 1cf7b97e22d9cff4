"""Sensor models: encoders, cameras and force sensors with their own rates, latencies
and noise. They read ground truth from a plant and hand out timestamped measurements."""
