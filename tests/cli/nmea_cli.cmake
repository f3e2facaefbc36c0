# `gyro horizon --nmea FILE|- --nmea-rate HZ`: the sentences' count and times, the CSV unchanged by them, and the
# options' errors named (included by cli_tests.cmake, which defines gyro_cli_test, GYRO and OUT). The sentences
# themselves are parsed by pynmea2 in tests/nmea.
if(NOT TARGET gyro_cli)
  return()
endif()

# t = 0, 0.5, ..., 60 s: 121 times, three sentences each
gyro_cli_test("nmea: 2 Hz over 60 s writes 121 groups of HDT, THS and ROT" 0 "nmea sentences written +363$"
              --csv ${OUT}/nmea1.csv 12 -- ${GYRO} horizon --speed 10 --t-end 60 --dt-out 10 --nmea ${OUT}/nmea1.nmea
                 --nmea-rate 2 --out ${OUT}/nmea1.csv)
# a sentence period longer than dt-out: every 4th output (t = 0, 4, ..., 100)
gyro_cli_test("nmea: 0.25 Hz at dt-out 1 s writes every fourth output" 0 "nmea sentences written +78$"
              -- ${GYRO} horizon --speed 10 --t-end 100 --dt-out 1 --nmea ${OUT}/nmea2.nmea --nmea-rate 0.25
                 --out ${OUT}/nmea2.csv)
# the NMEA outputs only read the dense output: the CSV is the one of a run without them, byte for byte
gyro_cli_test("nmea: the CSV with --nmea at 10 Hz is the CSV without it" 0 "status +completed"
              -- sh -c "${GYRO} horizon --speed 10 --manoeuvre turn --manoeuvre-start 600 --t-end 3600 --out ${OUT}/nmea3a.csv 2>/dev/null && ${GYRO} horizon --speed 10 --manoeuvre turn --manoeuvre-start 600 --t-end 3600 --nmea ${OUT}/nmea3.nmea --nmea-rate 10 --out ${OUT}/nmea3b.csv && cmp ${OUT}/nmea3a.csv ${OUT}/nmea3b.csv 1>&2")
gyro_cli_test("nmea: - writes the sentences to standard output" 0 "nmea sentences written +33$"
              -- sh -c "${GYRO} horizon --t-end 10 --dt-out 1 --nmea - --out ${OUT}/nmea4.csv > ${OUT}/nmea4.nmea && grep -c HEROT ${OUT}/nmea4.nmea | grep -qx 11")
gyro_cli_test("nmea: a rate incompatible with dt-out is rejected by name and value" 2
              "nmea-rate: expected a rate with dt-out x rate or 1/\\(dt-out x rate\\) a whole number \\(dt-out = 1 s\\), got 0.7"
              -- ${GYRO} horizon --t-end 10 --dt-out 1 --nmea ${OUT}/x.nmea --nmea-rate 0.7 --out ${OUT}/x.csv)
gyro_cli_test("nmea: a rate <= 0 is rejected by name" 2 "nmea-rate: expected a finite value > 0, got -2"
              -- ${GYRO} horizon --t-end 10 --nmea ${OUT}/x.nmea --nmea-rate -2 --out ${OUT}/x.csv)
gyro_cli_test("nmea: --nmea-rate without --nmea is rejected" 2 "nmea-rate: expected --nmea FILE\\|- with it, got 5"
              -- ${GYRO} horizon --t-end 10 --nmea-rate 5 --out ${OUT}/x.csv)
gyro_cli_test("nmea: --nmea - with the CSV on standard output is rejected" 2
              "nmea: expected a file, or --out FILE, when the CSV goes to standard output \\(--out -\\), got '-'"
              -- ${GYRO} horizon --t-end 10 --nmea -)
gyro_cli_test("nmea: an unwritable file is named" 2 "nmea: expected a writable file, got '${OUT}/no/such/dir.nmea'"
              -- ${GYRO} horizon --t-end 10 --nmea ${OUT}/no/such/dir.nmea --out ${OUT}/x.csv)
gyro_cli_test("nmea: --nmea with --estimate-delta is rejected" 2 "nmea: expected no NMEA output with --estimate-delta"
              -- ${GYRO} horizon --estimate-delta ${OUT}/horizon_malformed.csv --latitude-deg 60 --nmea ${OUT}/x.nmea)
gyro_cli_test("nmea: a malformed rate names the option" 2 "--nmea-rate = abc"
              -- ${GYRO} horizon --nmea ${OUT}/x.nmea --nmea-rate abc)
gyro_cli_test("nmea: an absurd rate is refused, not overflowed" 2 "nmea-rate: expected a rate with dt-out x rate .*, got 1e\\+300"
              -- ${GYRO} horizon --t-end 10 --nmea ${OUT}/x.nmea --nmea-rate 1e300 --out ${OUT}/x.csv)
gyro_cli_test("nmea: --nmea on the --out file is refused" 2 "nmea: expected an output of its own \\(--out already writes '${OUT}/nmea5.csv'\\)"
              -- ${GYRO} horizon --t-end 10 --nmea ${OUT}/nmea5.csv --out ${OUT}/nmea5.csv)
# a run refused once the outputs exist (the rhumb line due north reaches the pole before t-end) leaves an
# earlier NMEA file as it was: files are opened at their first sentence
file(WRITE ${OUT}/nmea6.nmea "earlier\n")
gyro_cli_test("nmea: a refused run leaves an existing NMEA file untouched" 2 "t-end: expected a route that does not reach a pole within the run"
              -- sh -c "${GYRO} horizon --speed 30 --t-end 1e9 --nmea ${OUT}/nmea6.nmea --out ${OUT}/nmea6.csv; s=$?; grep -qx earlier ${OUT}/nmea6.nmea && exit $s")
