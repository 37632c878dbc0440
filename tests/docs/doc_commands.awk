# The command lines of Markdown code blocks, for test_docs.sh. A code
# block is a run of lines indented by 4 spaces after a blank line, or the
# lines between ``` fences. A command line starts with aquasim, aquabench
# (bare or build/host/bin/...), or one of the shell words a procedure
# uses (kill, wait, echo, cmp, diff, cat, sed); a trailing backslash joins
# the next line; a trailing " # comment" is dropped. Lines after a command in the same block that are neither
# a command nor a '#' comment are its quoted output.
# Prints one record per line: CMD<TAB>file:line<TAB>command, or
# OUT<TAB>file:line<TAB>quoted output line.
function is_command(c) {
  return c ~ /^((build\/host\/bin\/)?(aquasim|aquabench)|kill|wait|echo|cmp|diff|cat|sed)( |$)/
}
FNR == 1 { fence = 0; inblock = 0; blank = 1; joining = 0; after_cmd = 0 }
{
  line = $0
  if (line ~ /^[ \t]*```/) { fence = !fence; after_cmd = 0; next }
  if (fence) code = line
  else if (line ~ /^    / && (inblock || blank)) { inblock = 1; code = substr(line, 5) }
  else {
    blank = line ~ /^[ \t]*$/
    if (!blank) { inblock = 0; after_cmd = 0 }
    next
  }
  blank = 0
  sub(/^[ \t]+/, "", code)
  if (joining) cmd = cmd " " code
  else { cmd = code; start = FNR }
  if (cmd ~ /\\$/) { sub(/[ \t]*\\$/, "", cmd); joining = 1; next }
  joining = 0
  if (is_command(cmd)) {
    sub(/[ \t]+#.*$/, "", cmd)  # a trailing comment (no command quotes a '#')
    print "CMD\t" FILENAME ":" start "\t" cmd; after_cmd = 1; next }
  if (after_cmd && cmd !~ /^#/ && cmd !~ /^[ \t]*$/) print "OUT\t" FILENAME ":" start "\t" cmd
}
