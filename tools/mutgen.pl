#!/usr/bin/perl
# mutgen.pl - writes mutants mechanically, for `make mutate-gen`
# (tools/mutate.sh runs them).
#
#   perl tools/mutgen.pl [--seed S] [--count PART=N ...] [--list] > mutants.txt
#
# Every source file of every part is read with its comments, strings and
# preprocessor lines blanked out, and each place where one of the
# operators below applies is a candidate mutant:
#   ror   a relational operator flipped (< <=, > >=, == !=)
#   aor   + into - and - into + (binary, and += -=)
#   lcr   && into || and back
#   const an integer constant moved by one (up, or down when it is not 0)
#   neg   the condition of an if or a while negated
#   del   an expression statement (a call or an assignment) deleted
# The candidates of each part are sampled with the seed, without the
# authors choosing any, and written as tests/mutations.txt blocks with a
# `line:` field: the mutant replaces that line, which must still read as
# `find:` when it is applied.  `tests:` are the suites that cover the part,
# cheapest first (tools/mutate.sh stops at the first that kills).
use strict;
use warnings;

# part => [files (globs), suites]
my @PARTS = (
    [decoder  => 'decoder/*.c decoder/*.h decoder/shared/*.c decoder/shared/*.h',
                 'unit:test_rc unit:test_wavelet unit:test_decoder unit:test_parts pinned unit:test_codec web'],
    [encoder  => 'encoder/*.c encoder/param/*.c encoder/remesh/*.c encoder/mesh/*.cc',
                 'unit:test_mesh_input unit:test_mesh unit:test_parts unit:test_wavelet robust unit:test_codec unit:test_param cli'],
    [host     => 'host/*.c',
                 'unit:test_cli unit:test_mesh unit:test_parts unit:test_metric unit:test_creature robust unit:test_codec unit:test_param cli'],
    [tools    => 'tools/sgi_*.c',
                 'robust cli'],
    [firmware => 'firmware_demo/*.c firmware_demo/qemu/*.c',
                 'unit:test_firmware usb qemu usb-qemu'],
    [flash    => 'tools/flash/*.c',
                 'usb'],
    [usb_emu  => 'tools/usb_emu/*.c',
                 'usb usb-qemu'],
);
my %COUNT = (decoder => 40, encoder => 35, host => 30, tools => 20, firmware => 35, flash => 25,
             usb_emu => 15);

my $seed = 1;
my $list = 0;
while (@ARGV) {
    my $a = shift @ARGV;
    if ($a eq '--seed') { $seed = shift @ARGV; }
    elsif ($a eq '--count') { my ($p, $n) = split /=/, shift @ARGV; $COUNT{$p} = $n; }
    elsif ($a eq '--list') { $list = 1; }
    elsif ($a eq '-h' || $a eq '--help') {
        print "usage: perl tools/mutgen.pl [--seed S] [--count PART=N ...] [--list]\n",
              "writes sampled mutants of every part as tests/mutations.txt blocks;\n",
              "--list prints how many candidates each part has\n";
        exit 0;
    }
    else { die "mutgen: unexpected argument '$a'\n"; }
}

# The text with comments, string and character literals and preprocessor
# lines blanked (same length), so that operators are found only in code.
sub blank {
    my ($text) = @_;
    my $out = '';
    my $n = length $text;
    my $i = 0;
    while ($i < $n) {
        my $c = substr($text, $i, 1);
        my $two = substr($text, $i, 2);
        if ($two eq '/*') {
            my $j = index($text, '*/', $i + 2);
            $j = $n - 2 if $j < 0;
            (my $s = substr($text, $i, $j + 2 - $i)) =~ s/[^\n]/ /g;
            $out .= $s;
            $i = $j + 2;
        } elsif ($two eq '//') {
            my $j = index($text, "\n", $i);
            $j = $n if $j < 0;
            $out .= ' ' x ($j - $i);
            $i = $j;
        } elsif ($c eq '"' || $c eq "'") {
            my $j = $i + 1;
            while ($j < $n && substr($text, $j, 1) ne $c) {
                $j++ if substr($text, $j, 1) eq '\\';
                $j++;
            }
            $out .= $c . (' ' x ($j - $i - 1)) . $c;
            $i = $j + 1;
        } else {
            $out .= $c;
            $i++;
        }
    }
    # preprocessor lines, with their continuations
    my @lines = split /\n/, $out, -1;
    my $cont = 0;
    for (@lines) {
        my $pp = $cont || /^\s*#/;
        $cont = $pp && /\\\s*$/;
        $_ = ' ' x length if $pp;
    }
    return @lines;
}

# the index just past the parenthesis that closes the one at $open
sub close_paren {
    my ($s, $open) = @_;
    my $depth = 0;
    for (my $i = $open; $i < length $s; $i++) {
        my $c = substr($s, $i, 1);
        $depth++ if $c eq '(';
        $depth-- if $c eq ')';
        return $i + 1 if $depth == 0;
    }
    return -1;
}

my %TYPEWORD = map { $_ => 1 } qw(return if else for while do switch case default break continue goto
    static const int unsigned signed char short long float double void struct union enum typedef
    extern volatile register inline size_t uint8_t uint16_t uint32_t uint64_t int8_t int16_t
    int32_t int64_t bool auto sizeof);

# the mutants of one line: [operator, mutated line]
sub line_mutants {
    my ($orig, $code) = @_;
    my @m;
    my $put = sub { my ($pos, $len, $rep) = @_; substr(my $s = $orig, $pos, $len) = $rep; $s };
    # relational operators, between spaces (not shifts, arrows or templates)
    while ($code =~ /(?<=\s)(<=|>=|==|!=|<|>)(?=\s)/g) {
        my ($op, $pos) = ($1, $-[1]);
        my %flip = ('<' => '<=', '<=' => '<', '>' => '>=', '>=' => '>', '==' => '!=', '!=' => '==');
        push @m, ['ror', $put->($pos, length $op, $flip{$op})];
    }
    # binary + and -, and += -=
    while ($code =~ /(?<=[\w\)\]] )([+-])(=?)(?= )/g) {
        my $pos = $-[1];
        push @m, ['aor', $put->($pos, 1, $1 eq '+' ? '-' : '+')];
    }
    while ($code =~ /(?<=\s)(&&|\|\|)(?=\s)/g) {
        push @m, ['lcr', $put->($-[1], 2, $1 eq '&&' ? '||' : '&&')];
    }
    # integer constants (decimal, not part of a name or a float)
    while ($code =~ /(?<![\w.])(\d+)(?![\w.])/g) {
        my ($v, $pos) = ($1, $-[1]);
        next if length $v > 9;
        push @m, ['const', $put->($pos, length $v, $v + 1)];
        push @m, ['const', $put->($pos, length $v, $v - 1)] if $v > 0;
    }
    # conditions of if and while whose parentheses close on the line
    while ($code =~ /\b(if|while) \(/g) {
        my $open = $+[0] - 1;
        my $end = close_paren($code, $open);
        next if $end < 0;
        my $cond = substr($orig, $open + 1, $end - $open - 2);
        push @m, ['neg', $put->($open, $end - $open, "(!($cond))")];
    }
    # a whole expression statement: a call or an assignment, not a declaration
    if ($code =~ /^(\s*)([A-Za-z_][\w]*)(.*);\s*$/) {
        my ($ind, $word, $rest) = ($1, $2, $3);
        my $stmt = $rest =~ /^\s*(\(|=[^=]|[-+*\/|&^]=|<<=|>>=|\+\+|--|->|\.|\[)/ && !$TYPEWORD{$word}
                   && $code !~ /[{}]/ && $code !~ /^\s*\w+\s+\**\w+\s*(=|;|\[)/;
        push @m, ['del', "$ind;"] if $stmt;
    }
    return @m;
}

# every candidate of a part: [file, line number, operator, original, mutant]
sub candidates {
    my ($globs) = @_;
    my @c;
    for my $file (sort map { glob } split ' ', $globs) {
        open my $fh, '<', $file or die "mutgen: $file: $!\n";
        local $/;
        my $text = <$fh>;
        close $fh;
        my @orig = split /\n/, $text, -1;
        my @code = blank($text);
        for my $i (0 .. $#orig) {
            next if $code[$i] !~ /\S/;
            push @c, [$file, $i + 1, $_->[0], $orig[$i], $_->[1]] for line_mutants($orig[$i], $code[$i]);
        }
    }
    return @c;
}

# a small linear congruential generator, the same on every machine
my $state = $seed % 2147483647 || 1;
sub rnd { my ($n) = @_; $state = ($state * 48271) % 2147483647; return $state % $n; }

my $total = 0;
for my $p (@PARTS) {
    my ($part, $globs, $suites) = @$p;
    my @c = candidates($globs);
    if ($list) {
        my %by;
        $by{$_->[2]}++ for @c;
        printf "%-9s %5d candidates (%s)\n", $part, scalar @c,
               join(', ', map { "$_ $by{$_}" } sort keys %by);
        next;
    }
    my $want = $COUNT{$part} // 0;
    $want = @c if $want > @c;
    # each mutant: an operator drawn evenly from those the part has (the
    # constants would otherwise be half of them), then one of its places
    my %by;
    push @{$by{$_->[2]}}, $_ for @c;
    for my $k (0 .. $want - 1) {
        my @ops = sort grep { @{$by{$_}} } keys %by;
        my $pool = $by{$ops[rnd(scalar @ops)]};
        my ($file, $line, $op, $orig, $mut) = @{splice @$pool, rnd(scalar @$pool), 1};
        $total++;
        (my $f = $orig) =~ s/^\s+//;
        (my $r = $mut) =~ s/^\s+//;
        printf "name: gen-%s-%03d\nwhat: %s at %s:%d (seed %s)\nfile: %s\nline: %d\nfind: %s\n"
             . "replace: %s\ntests: %s\n\n", $part, $k + 1, $op, $file, $line, $seed, $file, $line,
               $f, $r, $suites;
    }
}
print STDERR "mutgen: $total mutants, seed $seed\n" unless $list;
