# Mass-property model of the drilled body (docs/model.md, docs/sdd/massprops.md).
spinhold_fsw_library(spinhold_fsw_massprops SOURCES model.cpp DEPENDS spinhold_fsw_common)
