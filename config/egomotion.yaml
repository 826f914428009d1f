# dynavoid-egomotion core parameters (components/egomotion/README.md). Paper 3.3.
omega_max: 1.5          # rad/s, angular-rate gate (Table 2): drop clouds while any |omega_i| > it
state_max_age: 0.1      # s, reject a cloud when the nearest vehicle state is farther away in time
history_length: 64      # vehicle states kept (ring buffer)
overlap: true           # output Pcl_w U Pcl_{w-1}, pose = mean of the two (paper 3.3)
overlap_max_gap: 0.1    # s, the previous frame is overlapped only if at most this much older
compensation: true      # eq. 8 ego-motion compensation (false: newest state's pose as is)
# Camera on the body (body FLU), same as the scenario's camera.mount:
# rpy_deg = [roll, pitch, yaw] about body x, y, z, R = Rz*Ry*Rx; positive pitch tilts DOWN.
mount:
  xyz: [0.1, 0.0, 0.0]  # m
  rpy_deg: [0.0, 0.0, 0.0]  # level: crossing-20 (seeds 2001-2240) flew 0.225 collisions a world level, 0.225 pitched up 10, 0.383 up 20, 0.421 down 10
# --- node only (dynavoid-egomotion) ---
# The depth camera the clouds come from (PointCloud carries no intrinsics); copied
# into every WorldCloud. fx = (width/2)/tan(hfov/2), fy = (height/2)/tan(vfov/2),
# cx = width/2, cy = height/2. dynavoid-run passes the scenario's camera with --set.
camera:
  width: 424            # px
  height: 240           # px
  hfov_deg: 85.2        # deg
  vfov_deg: 58.0        # deg
  max_range: 8.0        # m, = dynavoid-camera's max_distance
topics:
  vehicle_state: dynavoid/vehicle_state   # in: VehicleState (Qos kState)
  cloud_camera: dynavoid/cloud_camera     # in: PointCloud (Qos kSensor)
  cloud_world: dynavoid/cloud_world       # out: WorldCloud (Qos kSensor)
