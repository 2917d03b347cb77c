// Loads every class named on the command line by name (next to lcm.jar and
// the generated jar), checks it is an LCM type, and round-trips a default
// instance through its own encoder and byte[] constructor. Exit 1 on any failure.
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.util.Arrays;

public class LoadLcmTypes {
    public static void main(String[] args) throws Exception {
        int failures = 0;
        for (String name : args) {
            try {
                Class<?> c = Class.forName(name);
                if (!lcm.lcm.LCMEncodable.class.isAssignableFrom(c))
                    throw new IllegalStateException("not an lcm.lcm.LCMEncodable");
                lcm.lcm.LCMEncodable m = (lcm.lcm.LCMEncodable) c.getConstructor().newInstance();
                // A default instance leaves strings and variable arrays null: give them empty values.
                for (java.lang.reflect.Field f : c.getFields()) {
                    if (java.lang.reflect.Modifier.isStatic(f.getModifiers()) || f.get(m) != null) continue;
                    if (f.getType() == String.class) f.set(m, "");
                    else if (f.getType().isArray())
                        f.set(m, java.lang.reflect.Array.newInstance(f.getType().getComponentType(), 0));
                }
                ByteArrayOutputStream bytes = new ByteArrayOutputStream();
                m.encode(new DataOutputStream(bytes));
                byte[] first = bytes.toByteArray();
                lcm.lcm.LCMEncodable back = (lcm.lcm.LCMEncodable) c.getConstructor(byte[].class).newInstance(first);
                ByteArrayOutputStream again = new ByteArrayOutputStream();
                back.encode(new DataOutputStream(again));
                if (!Arrays.equals(first, again.toByteArray()))
                    throw new IllegalStateException("re-encoding differs");
                long fingerprint = c.getField("LCM_FINGERPRINT").getLong(null);
                System.out.printf("loaded %s (fingerprint 0x%016x, %d bytes empty)%n", name, fingerprint, first.length);
            } catch (Throwable t) {
                System.out.println("FAILED " + name + ": " + t);
                failures++;
            }
        }
        if (args.length == 0) {
            System.out.println("FAILED: no class names given");
            failures++;
        }
        System.exit(failures == 0 ? 0 : 1);
    }
}
