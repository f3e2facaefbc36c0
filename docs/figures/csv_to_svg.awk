# CSV (t in column 1, y in column col) -> SVG polyline; x: hours, y: scaled to the largest |y|.
BEGIN { FS = "," }
NR == 1 { next }
{ t[n] = $1 / 3600; y[n] = $col; if ($col > m) m = $col; if (-$col > m) m = -$col; n++ }
END {
  W = 800; H = 300
  printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\">\n", W, H + 20
  printf "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
  printf "<line x1=\"0\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"#aaa\"/>\n", H / 2, W, H / 2
  for (h = 0; h <= t[n - 1]; h += 12) {
    x = h / t[n - 1] * W
    printf "<line x1=\"%.1f\" y1=\"0\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%d\" font-size=\"11\">%d h</text>\n", x, x, H, x + 2, H + 14, h
  }
  printf "<text x=\"4\" y=\"12\" font-size=\"11\">%s, full scale +-%.3g</text>\n", label, m
  printf "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"0.6\" points=\""
  for (i = 0; i < n; i++) printf "%.1f,%.1f ", t[i] / t[n - 1] * W, H / 2 - y[i] / m * H * 0.45
  printf "\"/>\n</svg>\n"
}
