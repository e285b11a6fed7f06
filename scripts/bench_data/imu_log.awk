# A still three-axis EuRoC IMU log of white noise for scripts/bench's day-long row:
#   awk -v seconds=S -v fs=HZ -f imu_log.awk > data.csv
# Stamps 1403636500000000000 + i*10^9/fs ns (EuRoC's epoch; written as "1403" and 15 digits,
# each below 2^53 so awk's doubles hold them exactly), rates uniform in +-0.005 rad/s.
BEGIN {
  srand(1)
  n = seconds * fs
  step = 1e9 / fs
  print "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1]"
  for (i = 0; i < n; i++)
    printf "1403%015.0f,%.9f,%.9f,%.9f\n", 636500000000000 + i * step, (rand() - 0.5) * 0.01,
           (rand() - 0.5) * 0.01, (rand() - 0.5) * 0.01
}
