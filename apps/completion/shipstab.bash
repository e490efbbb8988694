# bash completion for shipstab (installed by `cmake --install` into
# share/bash-completion/completions/shipstab). Verbs, flags and choices are read from the
# program's own help, so they never go stale.
_shipstab() {
  local cur prev words cword
  _init_completion || return
  local cli=${words[0]}
  if [[ $cword -eq 1 ]]; then
    local verbs
    verbs=$("$cli" --help 2>/dev/null | sed -n '/^Subcommands:/,$ s/^  \([a-z-]*\) .*/\1/p')
    COMPREPLY=($(compgen -W "$verbs --help --version" -- "$cur"))
    return
  fi
  local verb=${words[1]} help
  help=$("$cli" "$verb" --help 2>/dev/null) || return
  # The flag before the cursor takes a value: its choices (NAME|NAME) or file names.
  if [[ $prev == --* ]]; then
    local line
    line=$(grep -E "^ +$prev( |,)" <<<"$help" | head -1)
    local meta=${line#*$prev }
    meta=${meta%% *}
    if [[ $meta == *"|"* ]]; then
      COMPREPLY=($(compgen -W "${meta//|/ }" -- "$cur"))
      return
    fi
    case $prev in
      --vessel) _filedir toml; return ;;
      --scenario) _filedir toml; return ;;
      --out | --history | --plots-dir) _filedir; return ;;
    esac
    if [[ -n $meta && $meta != "..." && $meta != "(required)" ]]; then return; fi
  fi
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$(grep -oE -- '--[a-z0-9-]+' <<<"$help" | sort -u)" -- "$cur"))
  else
    [[ $verb == merge ]] && _filedir 'h5|hdf5'
  fi
}
complete -F _shipstab shipstab
