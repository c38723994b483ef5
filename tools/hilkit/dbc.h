/* dbc.h - hilkit dbc: a plant's default CAN mapping as a DBC file, or its signals as JSON. */
#ifndef HK_DBC_CMD_H
#define HK_DBC_CMD_H

#include <stdio.h>

/** hilkit dbc PLANT [options]; argv[0] is PLANT (the words after "dbc"). Returns the exit code. */
int hk_cmd_dbc(int argc, char **argv);

/** The usage lines of hilkit dbc (for hilkit --help). */
void hk_dbc_usage(FILE *f);

#endif
