#!/bin/sh
# A teacher for tests/exec_hostile.rs: answers query n with A A B A A (repeating) and rates 4,
# but misbehaves as MODE says at request AT (queries and Likert items counted together).
# It writes its process group to $DIR/pgid and leaves a sleeping child in the background, so
# the test can tell whether drivepref stopped the whole group.
# Usage: misbehave.sh DIR MODE AT
dir=$1 mode=$2 at=$3
read -r stat < /proc/$$/stat
set -- $stat
echo "$5" > "$dir/pgid"
sleep 1000 > /dev/null 2>&1 &
read -r hello
if [ "$mode" = early ]; then echo '{"answer":"B"}'; fi
n=0 q=0
while read -r line; do
  case "$line" in
    *'"type":"query"'*|*'"type":"likert"'*)
      n=$((n+1))
      if [ $n -eq "$at" ]; then
        case "$mode" in
          hang) sleep 1000 ;;
          partial) printf '{"answer":'; sleep 1000 ;;
          nonutf8) printf '\377\376\n'; continue ;;
          exit1) sleep 1000 & exit 1 ;;
          huge) tr '\0' x < /dev/zero; sleep 1000 ;;
        esac
      fi
      case "$line" in
        *'"type":"query"'*)
          q=$((q+1))
          case $((q % 5)) in 3) a=B b=A ;; *) a=A b=B ;; esac
          echo "{\"answer\":\"$a\"}"
          if [ "$mode" = twice ]; then echo "{\"answer\":\"$b\"}"; fi ;;
        *) echo '{"rating":4}' ;;
      esac ;;
    *)
      if [ "$mode" = ignore-end ]; then sleep 1000; fi
      exit 0 ;;
  esac
done
