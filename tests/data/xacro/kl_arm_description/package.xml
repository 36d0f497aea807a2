<?xml version="1.0"?>
<package format="3">
  <name>kl_arm_description</name>
  <version>0.1.0</version>
  <description>A five-joint test arm for kinlog's xacro importer: parameters in YAML, macros, conditionals.</description>
  <maintainer email="kinlog@example.org">kinlog</maintainer>
  <license>BSD-3-Clause</license>
</package>
