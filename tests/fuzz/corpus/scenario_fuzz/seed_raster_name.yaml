fire:
  ros_raster: "a \"file\".npy"
