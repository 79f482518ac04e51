# Writes the C file of the metal n, k tables (host/spectral/metals.h) to stdout from
# data/ior/metals.tsv (file, name, aliases, source: one metal a line, tab-separated) and the
# CSV files it names (wavelength_nm,n,k at 1 nm, 360-830 nm). Run by make:
#   awk -v dir=data/ior -f tools/gen_metal_tables.awk data/ior/metals.tsv > metal_tables.c
# A CSV that does not hold 471 rows at 360, 361, ..., 830 nm stops the build.
BEGIN {
    FS = "\t"
    print "/* Made by make (tools/gen_metal_tables.awk) from data/ior/metals.tsv and the CSV files it names; do not edit. */"
    print "#include <stddef.h>\n\n#include \"spectral/metals.h\"\n"
    count = 0
}
NR == 1 { next }   # the header
{
    file = dir "/" $1; lname = tolower($2)
    name[count] = $2; aliases[count] = $3; source[count] = $4
    printf "/* %s: %s */\n", $2, $4
    printf "static const float nk_%s[GJ_METAL_SAMPLES * 2] = {\n", lname
    rows = 0
    while ((getline line < file) > 0) {
        if (rows++ == 0) continue   # the CSV header
        split(line, v, ",")
        if (v[1] + 0 != 360 + rows - 2) { print file ": wavelength " v[1] " out of sequence" > "/dev/stderr"; exit 1 }
        printf "    %.6gf, %.6gf,\n", v[2], v[3]
    }
    close(file)
    if (rows - 1 != 471) { print file ": " rows - 1 " rows, not 471 (360..830 nm)" > "/dev/stderr"; exit 1 }
    print "};\n"
    count++
}
END {
    print "const gj_metal_entry gj_metal_table[] = {"
    for (i = 0; i < count; i++) {
        n = split(aliases[i], al, " ")
        list = ""
        for (k = 1; k <= n; k++) list = list "\"" al[k] "\", "
        printf "    {\"%s\", {%sNULL}, \"%s\", nk_%s},\n", name[i], list, source[i], tolower(name[i])
    }
    print "};"
    printf "const int gj_metal_count = %d;\n", count
}
