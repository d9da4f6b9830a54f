# Writes OUTPUT, a C++ file defining `const char* const wheelset::SYMBOL` with the bytes of INPUT.
file(READ ${INPUT} hex HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE ${OUTPUT}
  "// Generated from ${INPUT} at build time. Do not edit.\n"
  "namespace wheelset {\n"
  "namespace { const char kBytes[] = {${bytes} 0x00}; }\n"
  "extern const char* const ${SYMBOL};\n"
  "const char* const ${SYMBOL} = kBytes;\n"
  "}  // namespace wheelset\n")
