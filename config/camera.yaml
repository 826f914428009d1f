# dynavoid-camera core parameters (components/camera/README.md). Paper section 5.1.
# Distance filter: points whose range |p| from the optical centre is outside
# [min_distance, max_distance) are dropped (paper: drops >= 8 m).
enable_distance_filter: true
min_distance: 0.2          # m
max_distance: 8.0          # m
# Voxel filter: one point per voxel (centroid of its points, mean colour).
enable_voxel_filter: true
voxel_size: 0.1            # m
# Radius outlier filter on the voxelised cloud: keep a point when at least
# outlier_min_neighbours OTHER points lie within outlier_radius (paper: drop <= 13).
enable_outlier_filter: true
outlier_radius: 0.25       # m
outlier_min_neighbours: 14
# Frames larger than this are rejected.
max_width: 1280            # px
max_height: 720            # px
# --- node only (dynavoid-camera) ---
topics:
  rgbd: camera/rgbd                     # in: RgbdFrame, best effort (Qos kSensor)
  cloud_camera: dynavoid/cloud_camera   # out: PointCloud, best effort (Qos kSensor)
