#include "cli.h"

int main(int argc, char **argv)
{
    return npr_cli_main(argc, argv);
}
