# `gyro gyrocompass --earth wgs84` with the physical options: R = √(MN) and Somigliana's g at the latitude (the
# formulas are tested against GeographicLib in tests/models/earth_test.cpp; here that the CLI uses them). At 70° N,
# 30 kn, T_c = 4 min: g = 9.826094764, ν = √(g/√(MN)) = 0.001239610941 rad/s, μ = v/(√(MN) U cos φ) = 0.09677081438
# (the sphere's 0.001240882618 and 0.09712855719), printed to 10 digits. (Included by cli_tests.cmake.)
if(NOT TARGET gyro_cli)
  return()
endif()
gyro_cli_test("gyrocompass: --earth wgs84 takes nu and mu from the ellipsoid at the latitude" 0
              "nu \\[rad/s\\] +0\\.00123961094"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 70 --p 0.02 --earth wgs84
                 --out ${OUT}/gce1.csv)
gyro_cli_test("gyrocompass: --earth wgs84 with --earth-radius is refused by name" 2
              "earth-radius: expected no value with --earth wgs84 \\(the ellipsoid gives R and g at the latitude\\), got 6400000"
              -- ${GYRO} gyrocompass --speed-kn 30 --circulation-min 4 --latitude-deg 70 --p 0.02 --earth wgs84
                 --earth-radius 6.4e6 --out ${OUT}/x.csv)
gyro_cli_test("gyrocompass: --earth wgs84 without the physical options is refused by name" 2
              "earth: expected sphere without the physical options .*, got 'wgs84'"
              -- ${GYRO} gyrocompass --earth wgs84 --out ${OUT}/x.csv)
