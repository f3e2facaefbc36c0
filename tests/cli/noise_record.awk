# A 2-day azimuth "record" of pure noise at one sample a minute (uniform, +-5e-5 rad): no pulsation in it.
BEGIN {
  srand(1)
  print "t,azimuth_error"
  for (i = 0; i <= 2880; i++) printf "%d,%.6g\n", 60 * i, 1e-4 * (rand() - 0.5)
}
