# A complete mapping, indented, then a stray comma at the top level: yaml-cpp 0.7 LoadAll never returned.
  rotor: {blades: 4}
,
