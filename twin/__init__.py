"""The PyBullet digital twin: scene, robot, sensors, camera, simulated firmware and link."""
