# common/mk/dbc.mk: the DBC library (common/dbc.h), one file per job. dbc2c
# compiles the same files a second time, for the boot build (see dbc/module.mk).
DBC_LIB_SRCS := common/dbc_lex.c         # lexer, token-level "expect" helpers, errors, portability warnings
DBC_LIB_SRCS += common/dbc_parse.c       # statement loop, sections, dbc_parse_*() entry points
DBC_LIB_SRCS += common/dbc_parse_attr.c  # BA_DEF_, BA_DEF_DEF_, BA_
DBC_LIB_SRCS += common/dbc_check.c       # checks on a finished message: DLC fit, overlaps, multiplexing
DBC_LIB_SRCS += common/dbc_model.c       # look-ups, attribute defaults, derived fields, dbc_free()
DBC_LIB_SRCS += common/dbc_codec.c       # bit numbering, raw extract/insert, raw <-> physical
LIB_SRCS += $(DBC_LIB_SRCS)
CHECK_SRCS += $(DBC_LIB_SRCS)
# The DBC's generators (dbc2c, secoc-gen, shift-ref-gen): the library and the command line they share
# (tools/dbc_cli: it prints, so it is theirs, not libecbs.a's).
DBC_CLI_SRCS := tools/dbc_cli/dbc_cli.c $(DBC_LIB_SRCS)
CHECK_SRCS += tools/dbc_cli/dbc_cli.c
