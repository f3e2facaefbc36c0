# `--config FILE` (apps/cli/config.cpp, toml++): real TOML reaches the options, the command line wins, and
# every rejected file names the file, the line and the key (included by cli_tests.cmake, which defines
# gyro_cli_test, GYRO and OUT). Each test checks the effect (a summary line, a CSV width, a message).
if(NOT TARGET gyro_cli)
  return()
endif()
string(ASCII 239 187 191 BOM)  # UTF-8 byte order mark
file(WRITE ${OUT}/good.toml "P = 1.3\nbeta0 = 0.1 # rad\nt-end = 0.01\n")
file(WRITE ${OUT}/malformed.toml "P = = 1.3\n")
file(WRITE ${OUT}/unknown.toml "Pq = 1.3\n")
file(WRITE ${OUT}/cfg_underscore_float.toml "t-end = 0.012_5\n")
file(WRITE ${OUT}/cfg_underscore_int.toml "max-steps = 2_000\n")
file(WRITE ${OUT}/cfg_exponent.toml "t-end = 1.5e-2\n")
file(WRITE ${OUT}/cfg_precision.toml "mu = 0.1234567890123456_7\n")
file(WRITE ${OUT}/cfg_series_true.toml "series = true\n")
file(WRITE ${OUT}/cfg_series_false.toml "series = false\n")
file(WRITE ${OUT}/cfg_series_int.toml "series = 1\n")
file(WRITE ${OUT}/cfg_literal.toml "driver = 'cvode-adams'\nt-end = 0.01\n")
file(WRITE ${OUT}/cfg_escape.toml "driver = \"cvode\\u002Dadams\"\nt-end = 0.01\n")
file(WRITE ${OUT}/cfg_bom_crlf.toml "${BOM}t-end = 0.03\r\n# a comment\r\ndriver = \"dop853\"\r\n")
file(WRITE ${OUT}/cfg_duplicate.toml "P = 1.3\nbeta0 = 0.1\nP = 1.4\n")
file(WRITE ${OUT}/cfg_unknown_late.toml "# gyro cardan\nP = 1.3\n\nbeta-0 = 0.1\n")
file(WRITE ${OUT}/cfg_table.toml "[cardan]\nP = 1.3\n")
file(WRITE ${OUT}/cfg_dotted.toml "t-end = 0.01\nP.x = 1.3\n")
file(WRITE ${OUT}/cfg_array.toml "t-end = 0.01\nP = [1.3, 1.4]\n")
file(WRITE ${OUT}/cfg_nan.toml "P = nan\n")
file(WRITE ${OUT}/cfg_inf.toml "P = inf\n")
file(WRITE ${OUT}/cfg_negative.toml "omega = -1\n")
file(WRITE ${OUT}/cfg_float_for_int.toml "max-steps = 1.0e3\n")
file(WRITE ${OUT}/cfg_first.toml "t-end = 0.01\ndriver = 'cvode-adams'\n")
file(WRITE ${OUT}/cfg_second.toml "t-end = 0.02\n")

gyro_cli_test("a malformed config names the file and line" 2 "malformed.toml:1:5: ." -- ${GYRO} cardan --config ${OUT}/malformed.toml)
gyro_cli_test("an unknown config key is rejected" 2 "unknown.toml:1: unknown option 'Pq'" -- ${GYRO} cardan --config ${OUT}/unknown.toml)
gyro_cli_test("a missing config file is rejected" 2 "nonexistent.toml: cannot be read" -- ${GYRO} cardan --config ${OUT}/nonexistent.toml)
gyro_cli_test("a config file supplies options and the command line wins" 0 "t_end \\[s\\] +0.02"
              -- ${GYRO} cardan --config ${OUT}/good.toml --t-end 0.02 --out ${OUT}/cfg.csv)

# numbers
gyro_cli_test("config: underscores in a float" 0 "t_end \\[s\\] +0.0125$"
              -- ${GYRO} cardan --config ${OUT}/cfg_underscore_float.toml --out ${OUT}/cfg1.csv)
# 2_000 steps are too few for the default span: read as 2000 it fails (exit 3), unread it would pass
gyro_cli_test("config: underscores in an integer" 3 "too many steps"
              -- ${GYRO} cardan --config ${OUT}/cfg_underscore_int.toml --out ${OUT}/cfg2.csv)
gyro_cli_test("config: a float with an exponent" 0 "t_end \\[s\\] +0.015$"
              -- ${GYRO} cardan --config ${OUT}/cfg_exponent.toml --out ${OUT}/cfg3.csv)
# re-formatted (the underscore) yet exact: the JSON summary prints max_digits10
gyro_cli_test("config: a re-formatted float keeps full precision" 0 "\"mu\": 0\\.12345678901234566,"
              -- sh -c "${GYRO} gyrocompass --config ${OUT}/cfg_precision.toml --out ${OUT}/cfg4.csv --summary ${OUT}/cfg4.json && cat ${OUT}/cfg4.json 1>&2")
# CLI11 sees the number as typed (re-formatted it would read 1000.0)
gyro_cli_test("config: a float for an integer option is named as typed" 2 "--max-steps = 1\\.0e3$"
              -- ${GYRO} cardan --config ${OUT}/cfg_float_for_int.toml --out ${OUT}/x.csv)
gyro_cli_test("config: nan reaches the option's own validation" 2 "P: expected a finite value, got nan"
              -- ${GYRO} cardan --config ${OUT}/cfg_nan.toml --out ${OUT}/x.csv)
gyro_cli_test("config: inf reaches the option's own validation" 2 "P: expected a finite value, got inf"
              -- ${GYRO} cardan --config ${OUT}/cfg_inf.toml --out ${OUT}/x.csv)
gyro_cli_test("config: a negative number reaches the option's own validation" 2 "omega: expected a finite value > 0, got -1"
              -- ${GYRO} cardan --config ${OUT}/cfg_negative.toml --out ${OUT}/x.csv)

# booleans for a flag (gyrocompass --series adds 4 CSV columns: 23 instead of 19, with the status and message)
gyro_cli_test("config: series = true sets the flag" 0 "verdict"
              --csv ${OUT}/cfg5.csv 23 -- ${GYRO} gyrocompass --config ${OUT}/cfg_series_true.toml --out ${OUT}/cfg5.csv)
gyro_cli_test("config: series = false leaves the flag off" 0 "verdict"
              --csv ${OUT}/cfg6.csv 19 -- ${GYRO} gyrocompass --config ${OUT}/cfg_series_false.toml --out ${OUT}/cfg6.csv)
gyro_cli_test("config: series = false yields to --series on the command line" 0 "verdict"
              --csv ${OUT}/cfg7.csv 23 -- ${GYRO} gyrocompass --config ${OUT}/cfg_series_false.toml --series --out ${OUT}/cfg7.csv)
gyro_cli_test("config: a non-boolean for a flag is rejected by name" 2 "cfg_series_int.toml:1: expected true or false for 'series', got 1"
              -- ${GYRO} gyrocompass --config ${OUT}/cfg_series_int.toml --out ${OUT}/x.csv)

# strings and file encodings
gyro_cli_test("config: a single-quoted literal string" 0 "driver +cvode-adams$"
              -- ${GYRO} cardan --config ${OUT}/cfg_literal.toml --out ${OUT}/cfg8.csv)
gyro_cli_test("config: an escape in a basic string" 0 "driver +cvode-adams$"
              -- ${GYRO} cardan --config ${OUT}/cfg_escape.toml --out ${OUT}/cfg9.csv)
gyro_cli_test("config: a UTF-8 BOM and CRLF line endings" 0 "t_end \\[s\\] +0.03$"
              -- ${GYRO} cardan --config ${OUT}/cfg_bom_crlf.toml --out ${OUT}/cfg10.csv)

# rejected files name the file, the line and the key
gyro_cli_test("config: a duplicate key is rejected by name" 2 "cfg_duplicate.toml:3:[0-9]+: .*'P'"
              -- ${GYRO} cardan --config ${OUT}/cfg_duplicate.toml --out ${OUT}/x.csv)
gyro_cli_test("config: an unknown key names its line" 2 "cfg_unknown_late.toml:4: unknown option 'beta-0'"
              -- ${GYRO} cardan --config ${OUT}/cfg_unknown_late.toml --out ${OUT}/x.csv)
gyro_cli_test("config: a table is rejected by name" 2 "cfg_table.toml:1: table 'cardan' does not map to an option"
              -- ${GYRO} cardan --config ${OUT}/cfg_table.toml --out ${OUT}/x.csv)
gyro_cli_test("config: a dotted key is rejected as a table" 2 "cfg_dotted.toml:2: table 'P' does not map to an option"
              -- ${GYRO} cardan --config ${OUT}/cfg_dotted.toml --out ${OUT}/x.csv)
gyro_cli_test("config: an array is rejected by name" 2 "cfg_array.toml:2: array for 'P' does not map to an option"
              -- ${GYRO} cardan --config ${OUT}/cfg_array.toml --out ${OUT}/x.csv)

# several files apply in order (each keeps what the later ones leave alone), then the command line
gyro_cli_test("config: a later --config=FILE overrides an earlier one" 0 "t_end \\[s\\] +0.02$"
              -- ${GYRO} cardan --config ${OUT}/cfg_first.toml --config=${OUT}/cfg_second.toml --out ${OUT}/cfg11.csv)
gyro_cli_test("config: an earlier --config FILE still applies" 0 "driver +cvode-adams$"
              -- ${GYRO} cardan --config ${OUT}/cfg_first.toml --config=${OUT}/cfg_second.toml --out ${OUT}/cfg12.csv)
