# Helpers shared by the bench runners' summaries (plain awk: Debian's mawk).

# The value of key=value field `key` in a result line, or "".
function field(line, key,    i, parts, kv) {
  split(line, parts, " ")
  for (i in parts) { split(parts[i], kv, "="); if (kv[1] == key) return substr(parts[i], length(key) + 2) }
  return ""
}

# Median of the values v[key, 1..m] (insertion sort), compared as numbers
# (field() returns strings, which awk would compare as text).
function median(v, key, m,    i, j, x, a) {
  for (i = 1; i <= m; ++i) a[i] = v[key, i] + 0
  for (i = 2; i <= m; ++i) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; --j) a[j + 1] = a[j]; a[j + 1] = x }
  return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
}
