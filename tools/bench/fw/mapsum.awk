# mapsum.awk - sum the sizes in a GNU ld map by owner (kernel, models, port, app, other):
# flash = .text + .rodata + .data (its load image), RAM = .data + .bss. Prints
# "kernel_flash kernel_ram models_flash models_ram portapp_flash portapp_ram other_flash other_ram".
    /^Linker script and memory map/ { on = 1; next }
    !on { next }
    function hex(s,   v, i) {
      s = tolower(s); sub(/^0x/, "", s); v = 0
      for (i = 1; i <= length(s); i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1
      return v
    }
    function add(sec, size, file,   owner) {
      if (size == 0) return
      owner = "other"
      if (file ~ /libhk_(fw_)?kernel\.a/) owner = "kernel"
      else if (file ~ /libhk_(fw_)?models\.a/) owner = "models"
      else if (file ~ /hk_bm_/) owner = "port"
      else if (file ~ /hk_fw_/) owner = "app"
      if (sec ~ /^\.(text|rodata)/) { flash[owner] += size }
      else if (sec ~ /^\.data/) { flash[owner] += size; ram[owner] += size }
      else if (sec ~ /^\.bss/ || sec ~ /^COMMON/) { ram[owner] += size }
    }
    /^ [.A-Z][^ ]*$/ { pending = $1; next }
    /^ [.A-Z][^ ]* +0x[0-9a-f]+ +0x[0-9a-f]+ / { add($1, hex($3), $4); pending = ""; next }
    pending != "" && /^ +0x[0-9a-f]+ +0x[0-9a-f]+ / { add(pending, hex($2), $3); pending = ""; next }
    { pending = "" }
    END {
      printf "%d %d %d %d %d %d %d %d\n", flash["kernel"], ram["kernel"], flash["models"], ram["models"],
        flash["port"] + flash["app"], ram["port"] + ram["app"], flash["other"], ram["other"]
    }
